file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(sources)
  add_library(deconflict_io STATIC ${sources})
  target_link_libraries(deconflict_io PUBLIC deconflict_options deconflict_strategies deconflict_sim deconflict_model deconflict_core yaml-cpp nlohmann_json::nlohmann_json)
  # Geodetic .daa positions go to the local east-north-up frame with GeographicLib::LocalCartesian.
  target_include_directories(deconflict_io PRIVATE ${GeographicLib_INCLUDE_DIRS})
  target_link_libraries(deconflict_io PRIVATE ${GeographicLib_LIBRARIES})
else()  # not written yet
  add_library(deconflict_io INTERFACE)
  target_link_libraries(deconflict_io INTERFACE deconflict_options deconflict_strategies deconflict_sim deconflict_model deconflict_core yaml-cpp nlohmann_json::nlohmann_json)
endif()
