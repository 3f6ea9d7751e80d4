# Every plugin vilog ships goes through the conformance kit, exactly as a third party's would:
# `vilog check-plugin <library> [--fixture ...]` must exit 0. The folder source is checked on a data set that
# `vilog sim` writes first (a ctest fixture), so that check also covers the sim → folder path.
set(dataset_dir ${CMAKE_CURRENT_BINARY_DIR}/fixture_dataset)
add_test(NAME conformance.write_fixture_dataset
  COMMAND vilog sim ${PROJECT_SOURCE_DIR}/configs/sim/urban.yaml --out ${dataset_dir}
          --set source.duration_s=6 --set sensors.lidar0=null)
set_tests_properties(conformance.write_fixture_dataset PROPERTIES
  FIXTURES_SETUP vilog_fixture_dataset LABELS "unit;conformance")
configure_file(folder_fixture.yaml.in ${CMAKE_CURRENT_BINARY_DIR}/folder_fixture.yaml @ONLY)

# The sensors on their fixtures (configs/conformance/): a short noise-free simulated run through
# the production estimator, every factor checked at the simulator's truth.
set(fixtures ${PROJECT_SOURCE_DIR}/configs/conformance)
foreach(plugin chi2 keep_all schedule sim folder gnss imu)
  set(args $<TARGET_FILE:vilog_plugin_${plugin}>)
  if(plugin STREQUAL "folder")
    list(APPEND args --fixture ${CMAKE_CURRENT_BINARY_DIR}/folder_fixture.yaml)
  elseif(plugin STREQUAL "gnss" OR plugin STREQUAL "imu")
    list(APPEND args --fixture ${fixtures}/${plugin}.yaml)
  endif()
  add_test(NAME conformance.${plugin} COMMAND vilog check-plugin ${args})
  set_tests_properties(conformance.${plugin} PROPERTIES LABELS "unit;conformance" TIMEOUT 300)
  if(plugin STREQUAL "folder")
    set_tests_properties(conformance.${plugin} PROPERTIES FIXTURES_REQUIRED vilog_fixture_dataset)
  endif()
endforeach()
# The gnss fixture with a true clock offset: every check but the residual at the truth.
add_test(NAME conformance.gnss_time_offset
  COMMAND vilog check-plugin $<TARGET_FILE:vilog_plugin_gnss> --fixture ${fixtures}/gnss_time_offset.yaml)
set_tests_properties(conformance.gnss_time_offset PROPERTIES LABELS "unit;conformance" TIMEOUT 300)
# The lidar on its fixtures: ~40 s each in a release build (every one of its ~10 000 factors gets
# the kit's numeric Jacobians), so they run in the default suite but not instrumented (not `unit`).
foreach(fixture lidar lidar_time_offset)
  add_test(NAME conformance.${fixture}
    COMMAND vilog check-plugin $<TARGET_FILE:vilog_plugin_lidar> --fixture ${fixtures}/${fixture}.yaml)
  set_tests_properties(conformance.${fixture} PROPERTIES LABELS "integration;conformance" TIMEOUT 600)
endforeach()
# The camera on its fixtures (noise-free urban 25 s; the true offset 0, and 15 ms), every
# factor through the kit's checks, a feature's truth its track's landmark.
foreach(fixture camera camera_time_offset)
  add_test(NAME conformance.${fixture}
    COMMAND vilog check-plugin $<TARGET_FILE:vilog_plugin_camera> --fixture ${fixtures}/${fixture}.yaml)
  set_tests_properties(conformance.${fixture} PROPERTIES LABELS "integration;conformance" TIMEOUT 600)
endforeach()
