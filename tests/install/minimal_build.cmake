# Configures and builds the libraries with tests, benchmarks, TBB, MPI and Python all off: none of them is needed by the
# library. cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DBUILD_TYPE=... -DWERROR=... -DPIC=... -P minimal_build.cmake
# PIC is the calling build's position-independent code (on with its Python module): a compiler flag, not a
# dependency, taken as it is so that every compilation whose sources the options do not change is one ccache has.
set(dir ${BUILD_DIR}/minimal)
file(REMOVE_RECURSE ${dir})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${dir} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
                        -DDECONFLICT_WERROR=${WERROR} -DCMAKE_POSITION_INDEPENDENT_CODE=${PIC}
                        -DDECONFLICT_TESTS=OFF -DDECONFLICT_BENCHMARKS=OFF -DDECONFLICT_TBB=OFF -DDECONFLICT_MPI=OFF
                        -DDECONFLICT_PYTHON=OFF
                COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND ${CMAKE_COMMAND} --build ${dir} -j 2 --target deconflict_core deconflict_model deconflict_sim
                        deconflict_robust deconflict_encounters deconflict_strategies deconflict_eval deconflict_io
                        deconflict_report
                COMMAND_ERROR_IS_FATAL ANY)
