# Every plugin vilog ships goes through the conformance kit, exactly as a third party's would:
# `vilog check-plugin <library>` must exit 0. The folder source is checked on a data set that
# `vilog sim` writes first (a ctest fixture), so that check also covers the sim → folder path.
set(dataset_dir ${CMAKE_CURRENT_BINARY_DIR}/fixture_dataset)
add_test(NAME conformance.write_fixture_dataset
  COMMAND vilog sim ${PROJECT_SOURCE_DIR}/configs/sim/urban.yaml --out ${dataset_dir}
          --set source.duration_s=6 --set sensors.lidar0=null)
set_tests_properties(conformance.write_fixture_dataset PROPERTIES
  FIXTURES_SETUP vilog_fixture_dataset LABELS "unit;conformance")
configure_file(folder_fixture.yaml.in ${CMAKE_CURRENT_BINARY_DIR}/folder_fixture.yaml @ONLY)

foreach(plugin chi2 keep_all schedule sim folder gnss imu)
  set(args $<TARGET_FILE:vilog_plugin_${plugin}>)
  if(plugin STREQUAL "folder")
    list(APPEND args --fixture ${CMAKE_CURRENT_BINARY_DIR}/folder_fixture.yaml)
  endif()
  add_test(NAME conformance.${plugin} COMMAND vilog check-plugin ${args})
  set_tests_properties(conformance.${plugin} PROPERTIES LABELS "unit;conformance" TIMEOUT 300)
  if(plugin STREQUAL "folder")
    set_tests_properties(conformance.${plugin} PROPERTIES FIXTURES_REQUIRED vilog_fixture_dataset)
  endif()
endforeach()
