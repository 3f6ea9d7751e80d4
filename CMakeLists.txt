cmake_minimum_required(VERSION 3.18)
# C is enabled because Debian 12's PCL/VTK config needs MPI::MPI_C (see DESIGN.md build notes).
project(vilog VERSION 0.2.0 LANGUAGES C CXX)

option(VILOG_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VILOG_BUILD_EXAMPLES "Build the examples" ON)
option(VILOG_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(VILOG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake ${CMAKE_CURRENT_SOURCE_DIR}/sdk/cmake)
include(VilogCompileOptions)

# Everything a plugin or the kernel builds with comes from Debian 12's packages.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(Ceres REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(Threads REQUIRED)

# Build-tree layout: plugins land in one folder so the program finds them without installing.
set(VILOG_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
include(GNUInstallDirs)
set(VILOG_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/vilog/plugins)
# Installed binaries find libvilog_sdk relative to themselves (bin/ -> lib/, lib/vilog/plugins/ -> lib/).
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN/../..")

add_subdirectory(sdk)
# The conformance kit runs plugins through the kernel: beside it, not in sdk/ (DESIGN.md, layout).
add_subdirectory(conformance)
add_subdirectory(framework)
add_subdirectory(plugins)

if(VILOG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VILOG_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
