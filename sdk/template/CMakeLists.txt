# A vilog plugin built out of tree against the installed SDK. Copy this folder, rename the
# target and the class, and build:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<vilog install prefix> && cmake --build build
# then point vilog at it: `vilog plugins --path build` or `plugin_paths: [build]` in a config.
cmake_minimum_required(VERSION 3.18)
project(my_vilog_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(vilog 0.2 REQUIRED)

# The plugin's class (everything but its registration) as an object library, compiled once with
# the settings a plugin needs; a test program of yours links my_policy_objects too and calls the
# class directly, on the very objects the plugin ships.
vilog_add_plugin_objects(my_policy_objects SOURCES src/max_share_policy.cpp)
target_include_directories(my_policy_objects PUBLIC src)

# vilog_add_plugin() builds a MODULE library with hidden symbols and -fno-gnu-unique, linked
# against vilog::sdk only. Its output lands in this build folder.
vilog_add_plugin(my_policy
  SOURCES src/plugin.cpp
  OBJECTS my_policy_objects
  OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Its conformance test: vilog's conformance kit (vilog::conformance, installed with the SDK) run
# on the plugin just built, as `vilog check-plugin` runs it. `ctest` runs it.
add_executable(my_policy_conformance test/conformance_test.cpp)
target_link_libraries(my_policy_conformance PRIVATE vilog::conformance)
enable_testing()
add_test(NAME my_policy.conformance COMMAND my_policy_conformance $<TARGET_FILE:my_policy>)
