# Encounter generator, sweep flight, statistics, model loader, and the sweep CLI's determinism (threads, MPI).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(encounters_tests ${sources})
target_link_libraries(encounters_tests PRIVATE deconflict GTest::gtest_main)
target_compile_definitions(encounters_tests PRIVATE DECONFLICT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           DECONFLICT_CLI="$<TARGET_FILE:deconflict_cli>")
add_dependencies(encounters_tests deconflict_cli)
gtest_discover_tests(encounters_tests DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})

# The same sweep with 1 thread, 2 threads and 2 MPI ranks must give summary.json byte for byte.
set(sweep_args sweep --model ${PROJECT_SOURCE_DIR}/scenarios/encounters/default.yaml --encounters 150 --seed 7
    --strategy es,none,clairvoyant)
add_test(NAME SweepDeterminism.OneThread
         COMMAND deconflict_cli ${sweep_args} --threads 1 --out ${CMAKE_BINARY_DIR}/test-sweep/t1)
add_test(NAME SweepDeterminism.TwoThreads
         COMMAND deconflict_cli ${sweep_args} --threads 2 --out ${CMAKE_BINARY_DIR}/test-sweep/t2)
add_test(NAME SweepDeterminism.ThreadsSameBytes
         COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_BINARY_DIR}/test-sweep/t1/summary.json
                 ${CMAKE_BINARY_DIR}/test-sweep/t2/summary.json)
set_tests_properties(SweepDeterminism.OneThread PROPERTIES FIXTURES_SETUP sweep_t1)
set_tests_properties(SweepDeterminism.TwoThreads PROPERTIES FIXTURES_SETUP sweep_t2)
set_tests_properties(SweepDeterminism.ThreadsSameBytes PROPERTIES FIXTURES_REQUIRED "sweep_t1;sweep_t2")
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  # As root OpenMPI needs --allow-run-as-root; --oversubscribe lets 2 ranks start on a machine with fewer free slots.
  add_test(NAME SweepDeterminism.TwoMpiRanks
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:deconflict_cli>
                   ${sweep_args} --threads 1 --out ${CMAKE_BINARY_DIR}/test-sweep/mpi2)
  add_test(NAME SweepDeterminism.MpiSameBytes
           COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_BINARY_DIR}/test-sweep/t1/summary.json
                   ${CMAKE_BINARY_DIR}/test-sweep/mpi2/summary.json)
  set_tests_properties(SweepDeterminism.TwoMpiRanks PROPERTIES FIXTURES_SETUP sweep_mpi2 PROCESSORS 2)
  set_tests_properties(SweepDeterminism.MpiSameBytes PROPERTIES FIXTURES_REQUIRED "sweep_t1;sweep_mpi2")
endif()
