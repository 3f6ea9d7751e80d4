# The plugin host's tests, with their own test plugins. The plugins are built into this
# folder's binary dir (never into the real plugin folder, never installed):
#   plugins/      one good policy "test_good" 1.0.0, a source, one library per fault, and a
#                 plugin built against SDK ABI 1 ("test_abi1")
#   plugins_dup/  a second "test_good" (2.0.0): the duplicate-name and search-order tests
set(host_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins)
set(host_dup_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins_dup)
set(host_plugin_targets "")

# vilog_host_test_plugin(<suffix> <dir> <source> <definitions...>): libvilog_test_<suffix>.so
function(vilog_host_test_plugin suffix dir source)
  set(target vilog_test_${suffix})
  vilog_add_plugin(${target} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/plugins/${source}
                   OUTPUT_DIRECTORY ${dir} NO_INSTALL)
  target_compile_definitions(${target} PRIVATE ${ARGN})
  set(host_plugin_targets ${host_plugin_targets} ${target} PARENT_SCOPE)
endfunction()

vilog_host_test_plugin(good ${host_plugin_dir} good_policy.cpp
  VILOG_TEST_NAME="test_good" VILOG_TEST_VERSION="1.0.0")
vilog_host_test_plugin(good_dup ${host_dup_dir} good_policy.cpp
  VILOG_TEST_NAME="test_good" VILOG_TEST_VERSION="2.0.0")
vilog_host_test_plugin(source ${host_plugin_dir} test_source.cpp)
vilog_host_test_plugin(bad_magic ${host_plugin_dir} fault_plugin.cpp
  VILOG_TEST_NAME="test_bad_magic" VILOG_TEST_FIELD=magic VILOG_TEST_VALUE=0x12345678u)
vilog_host_test_plugin(abi_major ${host_plugin_dir} fault_plugin.cpp
  VILOG_TEST_NAME="test_abi_major" VILOG_TEST_FIELD=abi_major
  "VILOG_TEST_VALUE=(vilog::kAbiMajor + 1)")
# A plugin as SDK 0.1 (ABI 1.0) built it: the 1.x record, with abi_major 1.
vilog_host_test_plugin(abi1 ${host_plugin_dir} abi1_plugin.cpp)
vilog_host_test_plugin(abi_minor ${host_plugin_dir} fault_plugin.cpp
  VILOG_TEST_NAME="test_abi_minor" VILOG_TEST_FIELD=abi_minor
  "VILOG_TEST_VALUE=(vilog::kAbiMinor + 1)")
vilog_host_test_plugin(fingerprint ${host_plugin_dir} fault_plugin.cpp
  VILOG_TEST_NAME="test_fingerprint" VILOG_TEST_FIELD=sizeof_imu_sample
  "VILOG_TEST_VALUE=(sizeof(vilog::ImuSample) + 8)")
vilog_host_test_plugin(empty_name ${host_plugin_dir} fault_plugin.cpp VILOG_TEST_NAME="")
vilog_host_test_plugin(unknown_kind ${host_plugin_dir} fault_plugin.cpp
  VILOG_TEST_NAME="test_unknown_kind" VILOG_TEST_PLUGIN_KIND=7)
vilog_host_test_plugin(no_descriptor ${host_plugin_dir} fault_plugin.cpp
  VILOG_TEST_NAME="test_no_descriptor" VILOG_TEST_NO_DESCRIPTOR)
vilog_host_test_plugin(factory_throws ${host_plugin_dir} fault_plugin.cpp
  VILOG_TEST_NAME="test_factory_throws" VILOG_TEST_FACTORY_THROWS)
vilog_host_test_plugin(configure_throws ${host_plugin_dir} fault_plugin.cpp
  VILOG_TEST_NAME="test_configure_throws" VILOG_TEST_CONFIGURE_THROWS)
vilog_host_test_plugin(config_error ${host_plugin_dir} fault_plugin.cpp
  VILOG_TEST_NAME="test_config_error" VILOG_TEST_CONFIG_ERROR)

# A shared library that is not a plugin at all, and a file that is not a library.
add_library(vilog_test_not_a_plugin MODULE plugins/not_a_plugin.cpp)
set_target_properties(vilog_test_not_a_plugin PROPERTIES
  PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${host_plugin_dir})
target_link_libraries(vilog_test_not_a_plugin PRIVATE vilog_compile_options)
list(APPEND host_plugin_targets vilog_test_not_a_plugin)
file(MAKE_DIRECTORY ${host_plugin_dir})
file(WRITE ${host_plugin_dir}/libvilog_test_garbage.so
  "This file is named like a shared library, but it is text: the loader must refuse it\n"
  "with the dynamic linker's reason (an invalid ELF header), and nothing may crash.\n")

vilog_add_test(test_plugin_host SOURCES
  plugin_descriptor_check_test.cpp
  plugin_search_path_test.cpp
  plugin_library_test.cpp
  plugin_host_test.cpp
  plugins_subcommand_test.cpp)
target_compile_definitions(test_plugin_host PRIVATE
  VILOG_HOST_TEST_PLUGIN_DIR="${host_plugin_dir}"
  VILOG_HOST_TEST_DUP_DIR="${host_dup_dir}")
add_dependencies(test_plugin_host ${host_plugin_targets})
