# The encounter generator, and the sweep CLI's determinism (threads, MPI) and replay.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(encounters_tests ${sources})
target_link_libraries(encounters_tests PRIVATE deconflict deconflict_options GTest::gtest_main)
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
if(DECONFLICT_MPI AND MPIEXEC_EXECUTABLE)
  # As root OpenMPI needs --allow-run-as-root; --oversubscribe lets 2 ranks start on a machine with fewer free slots.
  add_test(NAME SweepDeterminism.TwoMpiRanks
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:deconflict_cli>
                   ${sweep_args} --threads 1 --out ${CMAKE_BINARY_DIR}/test-sweep/mpi2)
  add_test(NAME SweepDeterminism.MpiSameBytes
           COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_BINARY_DIR}/test-sweep/t1/summary.json
                   ${CMAKE_BINARY_DIR}/test-sweep/mpi2/summary.json)
  set_tests_properties(SweepDeterminism.TwoMpiRanks PROPERTIES FIXTURES_SETUP sweep_mpi2 PROCESSORS 2)
  if(DECONFLICT_SANITIZE)
    # Open MPI does not free what MPI_Init allocates (its components are unloaded first, so LeakSanitizer cannot
    # even name them for a suppression). Leaks are checked on the single-process sweeps above; memory errors and
    # undefined behaviour still stop this one.
    set_tests_properties(SweepDeterminism.TwoMpiRanks PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(SweepDeterminism.MpiSameBytes PROPERTIES FIXTURES_REQUIRED "sweep_t1;sweep_mpi2")
endif()

# The reciprocal sweep (every aircraft equipped, own flown beside it) with 1 thread, 2 threads and 2 MPI ranks: the
# same summary.json and encounters.jsonl byte for byte.
set(reciprocal_args sweep --model ${PROJECT_SOURCE_DIR}/scenarios/encounters/default.yaml --encounters 60 --seed 11
    --strategy es-robust,es,orca,mvp --equipage own,all)
add_test(NAME SweepDeterminism.ReciprocalOneThread
         COMMAND deconflict_cli ${reciprocal_args} --threads 1 --out ${CMAKE_BINARY_DIR}/test-sweep-all/t1)
add_test(NAME SweepDeterminism.ReciprocalTwoThreads
         COMMAND deconflict_cli ${reciprocal_args} --threads 2 --out ${CMAKE_BINARY_DIR}/test-sweep-all/t2)
set_tests_properties(SweepDeterminism.ReciprocalOneThread PROPERTIES FIXTURES_SETUP sweep_all_t1)
set_tests_properties(SweepDeterminism.ReciprocalTwoThreads PROPERTIES FIXTURES_SETUP sweep_all_t2)
foreach(file summary.json encounters.jsonl)
  add_test(NAME SweepDeterminism.ReciprocalThreadsSameBytes.${file}
           COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_BINARY_DIR}/test-sweep-all/t1/${file}
                   ${CMAKE_BINARY_DIR}/test-sweep-all/t2/${file})
  set_tests_properties(SweepDeterminism.ReciprocalThreadsSameBytes.${file} PROPERTIES
                       FIXTURES_REQUIRED "sweep_all_t1;sweep_all_t2")
endforeach()
if(DECONFLICT_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME SweepDeterminism.ReciprocalTwoMpiRanks
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np 2 $<TARGET_FILE:deconflict_cli>
                   ${reciprocal_args} --threads 1 --out ${CMAKE_BINARY_DIR}/test-sweep-all/mpi2)
  set_tests_properties(SweepDeterminism.ReciprocalTwoMpiRanks PROPERTIES FIXTURES_SETUP sweep_all_mpi2 PROCESSORS 2)
  if(DECONFLICT_SANITIZE)
    set_tests_properties(SweepDeterminism.ReciprocalTwoMpiRanks PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
  foreach(file summary.json encounters.jsonl)
    add_test(NAME SweepDeterminism.ReciprocalMpiSameBytes.${file}
             COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_BINARY_DIR}/test-sweep-all/t1/${file}
                     ${CMAKE_BINARY_DIR}/test-sweep-all/mpi2/${file})
    set_tests_properties(SweepDeterminism.ReciprocalMpiSameBytes.${file} PROPERTIES
                         FIXTURES_REQUIRED "sweep_all_t1;sweep_all_mpi2")
  endforeach()
endif()

# replay rebuilds an encounter of that sweep and exits non-zero unless it reproduces the recorded d_min exactly.
add_test(NAME SweepReplay.ReproducesRecordedDMin
         COMMAND deconflict_cli replay ${CMAKE_BINARY_DIR}/test-sweep/t1 --encounter 17 --strategy es
                 --out ${CMAKE_BINARY_DIR}/test-sweep/replay-17-es)
set_tests_properties(SweepReplay.ReproducesRecordedDMin PROPERTIES FIXTURES_REQUIRED sweep_t1)
add_test(NAME SweepReplay.ClairvoyantReproducesRecordedDMin
         COMMAND deconflict_cli replay ${CMAKE_BINARY_DIR}/test-sweep/t1 --encounter 5 --strategy clairvoyant
                 --out ${CMAKE_BINARY_DIR}/test-sweep/replay-5-clairvoyant)
set_tests_properties(SweepReplay.ClairvoyantReproducesRecordedDMin PROPERTIES FIXTURES_REQUIRED sweep_t1)

# SIGINT mid-sweep, then --resume: complete lines, an incomplete summary, then the uninterrupted sweep's bytes.
add_test(NAME SweepInterrupt.ResumeGivesTheUninterruptedBytes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_resume.sh $<TARGET_FILE:deconflict_cli>
                 ${PROJECT_SOURCE_DIR}/scenarios/encounters/default.yaml ${CMAKE_BINARY_DIR}/test-sweep-interrupt)
set_tests_properties(SweepInterrupt.ResumeGivesTheUninterruptedBytes PROPERTIES TIMEOUT 600 PROCESSORS 2)
