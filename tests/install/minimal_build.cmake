# Configures and builds the libraries with tests, benchmarks, TBB, MPI and Python all off: none of them is needed by the
# library. cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DBUILD_TYPE=... -DWERROR=... -P minimal_build.cmake
set(dir ${BUILD_DIR}/minimal)
file(REMOVE_RECURSE ${dir})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${dir} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
                        -DDECONFLICT_WERROR=${WERROR} -DDECONFLICT_TESTS=OFF -DDECONFLICT_BENCHMARKS=OFF
                        -DDECONFLICT_TBB=OFF -DDECONFLICT_MPI=OFF -DDECONFLICT_PYTHON=OFF
                COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND ${CMAKE_COMMAND} --build ${dir} -j 2 --target deconflict_core deconflict_model deconflict_sim
                        deconflict_robust deconflict_encounters deconflict_strategies deconflict_eval deconflict_io
                        deconflict_report
                COMMAND_ERROR_IS_FATAL ANY)
