# The layer rules of docs/architecture.md, checked on the sources themselves.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME Architecture.IncludesPointDown
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.py ${PROJECT_SOURCE_DIR})
