file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(sources)
  add_library(deconflict_strategies STATIC ${sources})
  target_link_libraries(deconflict_strategies PUBLIC deconflict_options deconflict_robust deconflict_sim deconflict_model deconflict_core)
else()  # not written yet
  add_library(deconflict_strategies INTERFACE)
  target_link_libraries(deconflict_strategies INTERFACE deconflict_options deconflict_robust deconflict_sim deconflict_model deconflict_core)
endif()
