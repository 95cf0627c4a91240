# The Python module (docs/python.md), tested with pytest (Debian's python3-pytest) against the CLI's own outputs: one
# ctest per test file, each with the build tree's package on PYTHONPATH (and no __pycache__ left in the sources).
if(NOT DECONFLICT_PYTHON)
  return()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(python_env PYTHONPATH=${CMAKE_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1)
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${python_tests})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME Python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(Python.${name} PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT
                       "${python_env};DECONFLICT_CLI=$<TARGET_FILE:deconflict_cli>;DECONFLICT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()

# The study example of examples/python produces its plot (a small sweep, to keep the test short).
add_test(NAME Python.example_study
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/study.py --encounters 200
                 --out ${CMAKE_CURRENT_BINARY_DIR}/study.png
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Python.example_study PROPERTIES LABELS python TIMEOUT 900 PROCESSORS 2
                     ENVIRONMENT
                     "${python_env};MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mpl")
