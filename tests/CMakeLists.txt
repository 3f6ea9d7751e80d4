# Tests mirror the source folders: tests/<area>/. An area with its own CMakeLists.txt builds
# what it needs (test plugins, fixtures); otherwise every <area>/*_test.cpp goes into one
# GoogleTest program `test_<area>` linked against the kernel.
find_package(GTest REQUIRED)
include(GoogleTest)

# Paths the tests read: the shared recorded data beside the checkout, and the repo itself.
get_filename_component(VILOG_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
set(VILOG_TEST_DEFINITIONS
  VILOG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VILOG_SHARED_DATA_DIR="${VILOG_SHARED_DATA_DIR}"
  VILOG_TEST_PLUGIN_DIR="${VILOG_PLUGIN_OUTPUT_DIR}"
  VILOG_BINARY_DIR="${PROJECT_BINARY_DIR}"
  VILOG_EXECUTABLE="$<TARGET_FILE:vilog>")

# vilog_add_test(<name> SOURCES <files...> [LIBRARIES <libs...>] [LABELS <labels...>])
function(vilog_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE vilog_kernel GTest::gtest GTest::gtest_main GTest::gmock
                        vilog_compile_options ${ARG_LIBRARIES})
  target_compile_definitions(${name} PRIVATE ${VILOG_TEST_DEFINITIONS})
  add_dependencies(${name} vilog)
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # ctest names read <area>.<Suite>.<Test> so that `ctest -R <area>` selects an area.
  string(REGEX REPLACE "^test_" "" prefix ${name})
  # gtest_discover_tests (CMake 3.25) loses all but the first item of a list-valued LABELS
  # property on its way into the discovery script: the first label goes to the tests, the
  # others to the folder's LABELS property, which CTest adds to every test of the folder.
  set(other_labels ${ARG_LABELS})
  list(POP_FRONT other_labels first_label)
  if(other_labels)
    set_property(DIRECTORY APPEND PROPERTY LABELS ${other_labels})
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       TEST_PREFIX "${prefix}." PROPERTIES LABELS "${first_label}")
endfunction()

file(GLOB VILOG_TEST_AREAS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area_dir ${VILOG_TEST_AREAS})
  if(NOT IS_DIRECTORY ${area_dir})
    continue()
  endif()
  get_filename_component(area ${area_dir} NAME)
  if(EXISTS ${area_dir}/CMakeLists.txt)
    add_subdirectory(${area_dir})
  else()
    file(GLOB area_sources CONFIGURE_DEPENDS ${area_dir}/*_test.cpp)
    if(area_sources)
      vilog_add_test(test_${area} SOURCES ${area_sources})
    endif()
  endif()
endforeach()
