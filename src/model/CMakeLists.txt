file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(sources)
  add_library(deconflict_model STATIC ${sources})
  target_link_libraries(deconflict_model PUBLIC deconflict_options deconflict_core)
else()  # not written yet
  add_library(deconflict_model INTERFACE)
  target_link_libraries(deconflict_model INTERFACE deconflict_options deconflict_core)
endif()
