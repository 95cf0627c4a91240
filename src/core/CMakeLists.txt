file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(sources)
  add_library(deconflict_core STATIC ${sources})
  target_link_libraries(deconflict_core PUBLIC deconflict_options )
else()  # not written yet
  add_library(deconflict_core INTERFACE)
  target_link_libraries(deconflict_core INTERFACE deconflict_options )
endif()
