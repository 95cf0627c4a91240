file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(deconflict_bench ${sources})
target_link_libraries(deconflict_bench PRIVATE deconflict deconflict_options benchmark::benchmark_main)
target_compile_definitions(deconflict_bench PRIVATE DECONFLICT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
