# Fuzz targets (docs/reliability.md): one LLVMFuzzerTestOneInput per file. With DECONFLICT_FUZZ (clang, `make fuzz`)
# each is a libFuzzer executable fuzz_<target>; with the tests (`make test`, any compiler) each is also linked with
# replay_main.cpp into fuzz_<target>_replay, which runs the committed corpus fuzz/corpus/<target>/ as a ctest.
set(deconflict_fuzz_targets decide_line decide_session scenario_yaml encounter_model_yaml core_decide)
# Every target links io, which brings every layer below it; none needs the report layer (nor its embedded Plotly).

if(DECONFLICT_FUZZ)
  add_custom_target(fuzz_targets)
  foreach(target ${deconflict_fuzz_targets})
    add_executable(fuzz_${target} ${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE deconflict_io)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets fuzz_${target})
  endforeach()
endif()

if(DECONFLICT_TESTS)
  foreach(target ${deconflict_fuzz_targets})
    add_executable(fuzz_${target}_replay ${target}.cpp replay_main.cpp)
    target_link_libraries(fuzz_${target}_replay PRIVATE deconflict_io deconflict_options)
    add_test(NAME Fuzz.${target}.CorpusReplays
             COMMAND fuzz_${target}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  endforeach()
endif()
