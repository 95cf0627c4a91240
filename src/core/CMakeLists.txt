file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(deconflict_core STATIC ${sources})
target_link_libraries(deconflict_core PUBLIC deconflict_options )
