file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(deconflict_cli ${sources})
set_target_properties(deconflict_cli PROPERTIES OUTPUT_NAME deconflict)
target_link_libraries(deconflict_cli PRIVATE deconflict CLI11::CLI11 nlohmann_json::nlohmann_json)
