# World-frame changes end to end (issue #8): two GNSS receivers on the urban IG suite (one
# aligns the world, the other joins it).

vilog_add_test(test_world_frame SOURCES world_frame_test.cpp LABELS "unit;end_to_end")
target_compile_definitions(test_world_frame PRIVATE
  VILOG_WORLD_FRAME_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_include_directories(test_world_frame PRIVATE ${PROJECT_SOURCE_DIR}/tests/end_to_end)
add_dependencies(test_world_frame vilog_plugin_sim vilog_plugin_imu vilog_plugin_gnss
                 vilog_plugin_chi2)
