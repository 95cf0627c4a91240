file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(deconflict_cli ${sources})
set_target_properties(deconflict_cli PROPERTIES OUTPUT_NAME deconflict)
target_link_libraries(deconflict_cli PRIVATE deconflict deconflict_options CLI11::CLI11 nlohmann_json::nlohmann_json)
if(DECONFLICT_MPI)
  target_link_libraries(deconflict_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(deconflict_cli PRIVATE DECONFLICT_HAVE_MPI=1)
endif()

# `deconflict --version`: the version and the commit this build was configured from.
find_package(Git QUIET)
set(DECONFLICT_COMMIT unknown)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE status)
  if(status EQUAL 0 AND NOT commit STREQUAL "")
    set(DECONFLICT_COMMIT ${commit})
  endif()
endif()
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)
target_include_directories(deconflict_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR})

install(TARGETS deconflict_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
