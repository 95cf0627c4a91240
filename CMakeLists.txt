cmake_minimum_required(VERSION 3.25)
project(deconflict VERSION 0.2.0 DESCRIPTION "3-D collision avoidance for fixed-wing UAVs with unknown accelerations" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(DECONFLICT_WERROR "Treat warnings as errors (CI builds)" OFF)
# Compile through ccache where it is installed (scripts/install-deps.sh installs it) and no launcher is given: the
# test that builds the libraries again without the optional dependencies (tests/install) then compiles only the
# sources those change, instead of every source a second time.
option(DECONFLICT_CCACHE "Compile through ccache when it is installed" ON)
if(DECONFLICT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(DECONFLICT_CCACHE_PROGRAM ccache)
  if(DECONFLICT_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${DECONFLICT_CCACHE_PROGRAM})
  endif()
endif()
# What the library does not need; each is on here (and in the Makefile), and the library and the CLI configure and
# build with all five off (tests/install: BuildWithoutOptionalDependencies).
option(DECONFLICT_TESTS "Build the tests (GoogleTest)" ON)
option(DECONFLICT_BENCHMARKS "Build the benchmarks (Google Benchmark)" ON)
option(DECONFLICT_TBB "Fly sweeps on threads with TBB (serially without it)" ON)
option(DECONFLICT_MPI "Split sweeps across MPI ranks in the CLI" ON)
option(DECONFLICT_PYTHON "Build the Python module `import deconflict` (pybind11, numpy)" ON)
# Reliability builds (docs/reliability.md), each in a tree of its own: every target of this repository compiled and
# linked with AddressSanitizer and UndefinedBehaviorSanitizer (`make test-sanitize`), or, with clang, the fuzz
# targets of fuzz/ as libFuzzer executables with the libraries instrumented for coverage (`make fuzz`).
option(DECONFLICT_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(DECONFLICT_FUZZ "Build the libFuzzer targets of fuzz/ (clang; implies DECONFLICT_SANITIZE)" OFF)
if(DECONFLICT_SANITIZE OR DECONFLICT_FUZZ)
  # Any undefined behaviour stops the test that hit it, instead of a message nobody reads.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DECONFLICT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DECONFLICT_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# .daa geodetic frames (Debian ships a find module and no package config; cmake/ wraps it in a target).
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib /usr/local/share/cmake/GeographicLib)
find_package(GeographicLib REQUIRED)
include(cmake/deconflictGeographicLibTarget.cmake)
if(DECONFLICT_TBB)
  find_package(TBB REQUIRED)
endif()
if(DECONFLICT_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
if(DECONFLICT_PYTHON)
  # The Python module is a shared object that links the layers' static libraries, so they must be PIC.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Warnings for the code of this repository only; never exported.
add_library(deconflict_options INTERFACE)
target_compile_options(deconflict_options INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${DECONFLICT_WERROR}>:-Werror>)
# GCC 12 at -O2 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329) wherever the io and eval
# code builds messages, keys and Markdown by concatenation; the one switch for it is here, not a pragma in each file.
target_compile_options(deconflict_options INTERFACE
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_GREATER_EQUAL:$<CXX_COMPILER_VERSION>,12>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)

# One static library per layer, dependencies pointing down (docs/architecture.md):
#   core <- model <- sim <- {robust, encounters} <- strategies <- eval <- io <- report <- apps
# Each sees the public headers and its own src/<layer> (private); `uses` are the layers (and packages) its public
# headers need, `private_uses` what only its sources need.
function(deconflict_layer layer)
  cmake_parse_arguments(arg "" "" "USES;PRIVATE_USES;SOURCES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${layer}/*.cpp)
  add_library(deconflict_${layer} STATIC ${sources} ${arg_SOURCES})
  target_include_directories(deconflict_${layer} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                                PRIVATE ${PROJECT_SOURCE_DIR}/src/${layer})
  target_link_libraries(deconflict_${layer} PUBLIC ${arg_USES}
                                            PRIVATE $<BUILD_INTERFACE:deconflict_options> ${arg_PRIVATE_USES})
  # The public headers are C++20 (std::numbers, std::span): whoever links a layer, in the tree or installed, gets it.
  target_compile_features(deconflict_${layer} PUBLIC cxx_std_20)
  set_target_properties(deconflict_${layer} PROPERTIES EXPORT_NAME ${layer})
  set_property(GLOBAL APPEND PROPERTY deconflict_layers deconflict_${layer})
endfunction()

add_subdirectory(src/core)
add_subdirectory(src/model)
add_subdirectory(src/sim)
add_subdirectory(src/robust)
add_subdirectory(src/encounters)
add_subdirectory(src/strategies)
add_subdirectory(src/eval)
add_subdirectory(src/io)
add_subdirectory(src/report)

# The library as one target for embedding: #include <deconflict/deconflict.hpp> (everything) or
# <deconflict/embed.hpp> (core, model, sim, strategies; no JSON, YAML or CLI).
add_library(deconflict INTERFACE)
add_library(deconflict::deconflict ALIAS deconflict)
target_link_libraries(deconflict INTERFACE deconflict_report deconflict_io deconflict_eval deconflict_strategies
                      deconflict_encounters deconflict_robust deconflict_sim deconflict_model deconflict_core)
target_compile_features(deconflict INTERFACE cxx_std_20)
if(DECONFLICT_SANITIZE)
  # Instrumented libraries need the sanitizer runtimes: an installed sanitizer build passes them on to whoever links it.
  target_link_options(deconflict INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(apps/deconflict)
if(DECONFLICT_PYTHON)
  add_subdirectory(python)
endif()

# Installed: the libraries, the headers, the CLI and a CMake package (find_package(deconflict) gives
# deconflict::deconflict; tests/install builds examples/ against a staged install).
include(CMakePackageConfigHelpers)
get_property(layers GLOBAL PROPERTY deconflict_layers)
install(TARGETS deconflict ${layers} EXPORT deconflictTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/deconflict DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/deconflict)
install(EXPORT deconflictTargets NAMESPACE deconflict:: DESTINATION ${package_dir})
configure_package_config_file(cmake/deconflictConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/deconflictConfig.cmake
                              INSTALL_DESTINATION ${package_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/deconflictConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/deconflictConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/deconflictConfigVersion.cmake cmake/deconflictGeographicLibTarget.cmake
        DESTINATION ${package_dir})

if(DECONFLICT_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(examples)
endif()
if(DECONFLICT_TESTS OR DECONFLICT_FUZZ)
  add_subdirectory(fuzz)
endif()
if(DECONFLICT_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
