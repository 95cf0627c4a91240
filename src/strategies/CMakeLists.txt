file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(deconflict_strategies STATIC ${sources})
target_link_libraries(deconflict_strategies PUBLIC deconflict_options deconflict_model deconflict_core)
