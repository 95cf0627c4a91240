file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/encounters/*.cpp)
if(sources)
  add_library(deconflict_sim STATIC ${sources})
  target_link_libraries(deconflict_sim PUBLIC deconflict_options deconflict_model deconflict_core)
else()  # not written yet
  add_library(deconflict_sim INTERFACE)
  target_link_libraries(deconflict_sim INTERFACE deconflict_options deconflict_model deconflict_core)
endif()
