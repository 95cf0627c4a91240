cmake_minimum_required(VERSION 3.25)
project(deconflict VERSION 0.1.0 DESCRIPTION "3-D collision avoidance for fixed-wing UAVs with unknown accelerations" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(DECONFLICT_WERROR "Treat warnings as errors (CI builds)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
# Monte Carlo sweeps: threads through TBB; ranks through MPI when it is installed (the sweep also runs without it).
find_package(TBB REQUIRED)
find_package(MPI COMPONENTS CXX)
# .daa geodetic frames. Debian's libgeographiclib-dev ships a find module (FindGeographicLib.cmake), no package config.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib /usr/local/share/cmake/GeographicLib)
find_package(GeographicLib REQUIRED)

add_library(deconflict_options INTERFACE)
target_compile_options(deconflict_options INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${DECONFLICT_WERROR}>:-Werror>)
target_include_directories(deconflict_options INTERFACE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(deconflict_options INTERFACE Eigen3::Eigen Boost::headers)

# Layers, dependencies pointing down: core <- model <- sim <- strategies <- io <- apps (docs/design.md section 2).
add_subdirectory(src/core)
add_subdirectory(src/model)
add_subdirectory(src/sim)
add_subdirectory(src/robust)
add_subdirectory(src/strategies)
add_subdirectory(src/io)
add_subdirectory(src/report)

# The library as one target for embedding: #include <deconflict/deconflict.hpp>.
add_library(deconflict INTERFACE)
add_library(deconflict::deconflict ALIAS deconflict)
target_link_libraries(deconflict INTERFACE $<TARGET_NAME_IF_EXISTS:deconflict_report> deconflict_io deconflict_strategies deconflict_robust deconflict_sim deconflict_model deconflict_core)

add_subdirectory(apps/deconflict)

enable_testing()
add_subdirectory(tests)
add_subdirectory(examples)
add_subdirectory(bench)
