# The conformance kit's tests: the kit on the real policy, source and sensor plugins of the
# build, and on deliberately broken plugins built here (never into the real plugin folder, never
# installed), which the kit must fail.
set(conformance_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins)

# vilog_conformance_test_plugin(<suffix> <source> <definitions...>): libvilog_conformance_<suffix>.so
set(conformance_plugin_targets "")
function(vilog_conformance_test_plugin suffix source)
  set(target vilog_conformance_${suffix})
  vilog_add_plugin(${target} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/plugins/${source}
                   OUTPUT_DIRECTORY ${conformance_plugin_dir} NO_INSTALL)
  target_compile_definitions(${target} PRIVATE ${ARGN})
  set(conformance_plugin_targets ${conformance_plugin_targets} ${target} PARENT_SCOPE)
endfunction()

vilog_conformance_test_plugin(removes_imu broken_policy.cpp
  VILOG_BROKEN_NAME="conformance_removes_imu" VILOG_BROKEN_REMOVES_IMU)
vilog_conformance_test_plugin(nondeterministic broken_policy.cpp
  VILOG_BROKEN_NAME="conformance_nondeterministic" VILOG_BROKEN_NONDETERMINISTIC)
vilog_conformance_test_plugin(lax_configure broken_policy.cpp
  VILOG_BROKEN_NAME="conformance_lax_configure" VILOG_BROKEN_LAX_CONFIGURE)
vilog_conformance_test_plugin(good broken_policy.cpp
  VILOG_BROKEN_NAME="conformance_good")

# Broken sensors: the GNSS plugin (its object library, compiled once) behind a proxy with one
# fault each, named conformance_sensor_<suffix>.
function(vilog_conformance_test_sensor suffix)
  set(target vilog_conformance_sensor_${suffix})
  vilog_add_plugin(${target} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/plugins/broken_sensor.cpp
                   OBJECTS vilog_plugin_gnss_objects
                   OUTPUT_DIRECTORY ${conformance_plugin_dir} NO_INSTALL)
  target_compile_definitions(${target} PRIVATE
    VILOG_BROKEN_NAME="conformance_sensor_${suffix}" ${ARGN})
  set(conformance_plugin_targets ${conformance_plugin_targets} ${target} PARENT_SCOPE)
endfunction()

vilog_conformance_test_sensor(good)
vilog_conformance_test_sensor(flipped_jacobian VILOG_BROKEN_FLIPPED_JACOBIAN)
vilog_conformance_test_sensor(nan_residual VILOG_BROKEN_NAN_RESIDUAL)
vilog_conformance_test_sensor(random_residual VILOG_BROKEN_RANDOM_RESIDUAL)
vilog_conformance_test_sensor(marginalised_block VILOG_BROKEN_MARGINALISED_BLOCK)
vilog_conformance_test_sensor(ready_goes_back VILOG_BROKEN_READY_GOES_BACK)
vilog_conformance_test_sensor(trusts_input VILOG_BROKEN_TRUSTS_INPUT)
vilog_conformance_test_sensor(throws_on_old_stamp VILOG_BROKEN_THROWS_ON_OLD_STAMP)

vilog_add_test(test_conformance
  SOURCES
    factor_checks_test.cpp
    parameter_checks_test.cpp
    policy_checks_test.cpp
    plugin_checker_test.cpp
    source_checks_test.cpp
    sensor_checks_test.cpp
    check_plugin_command_test.cpp
  LIBRARIES vilog_conformance)
target_compile_definitions(test_conformance PRIVATE
  VILOG_CONFORMANCE_TEST_PLUGIN_DIR="${conformance_plugin_dir}")
add_dependencies(test_conformance ${conformance_plugin_targets}
  vilog_plugin_chi2 vilog_plugin_keep_all vilog_plugin_schedule vilog_plugin_imu vilog_plugin_gnss)
foreach(source_plugin vilog_plugin_sim vilog_plugin_folder)
  if(TARGET ${source_plugin})
    add_dependencies(test_conformance ${source_plugin})
  endif()
endforeach()
