vilog_add_test(test_pipeline
  SOURCES run_assembly_test.cpp dataset_export_test.cpp cli_errors_test.cpp stamp_shift_test.cpp
  LIBRARIES vilog_conformance)
add_dependencies(test_pipeline vilog_plugin_sim vilog_plugin_folder vilog_plugin_chi2
                 vilog_plugin_imu vilog_plugin_gnss
                 vilog_plugin_keep_all vilog_plugin_schedule)
