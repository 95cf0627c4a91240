# The library as others get it: installed and found with find_package, and built without the optional
# dependencies. Both configure and build other trees; the second compiles through ccache where it is installed
# (DECONFLICT_CCACHE), so only the sources the missing options change are compiled again.
add_test(NAME Install.FindPackageBuildsAndRunsTheExamples
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DPYTHON=$<$<BOOL:${DECONFLICT_PYTHON}>:${Python3_EXECUTABLE}>
                 -DPYTHON_SITE=${DECONFLICT_PYTHON_INSTALL_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/find_package.cmake)
add_test(NAME Install.BuildsWithoutOptionalDependencies
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DWERROR=${DECONFLICT_WERROR}
                 -DPIC=$<BOOL:${CMAKE_POSITION_INDEPENDENT_CODE}> -P ${CMAKE_CURRENT_SOURCE_DIR}/minimal_build.cmake)
set_tests_properties(Install.FindPackageBuildsAndRunsTheExamples Install.BuildsWithoutOptionalDependencies
                     PROPERTIES TIMEOUT 1800 PROCESSORS 2 LABELS install)
