file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(deconflict_model STATIC ${sources})
target_link_libraries(deconflict_model PUBLIC deconflict_options deconflict_core)
