# World-frame changes end to end (issue #8): two GNSS receivers on the urban IG suite (one
# aligns the world, the other joins it), and a test sensor plugin that keeps a world-frame point
# and per-keyframe offsets across the heading alignment. The plugin is built into this folder's
# binary dir (never into the real plugin folder, never installed) and loaded by plugin_paths.
set(world_frame_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins)
vilog_add_plugin(vilog_test_world_probe SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/plugins/world_probe.cpp
                 OUTPUT_DIRECTORY ${world_frame_plugin_dir} NO_INSTALL)

vilog_add_test(test_world_frame SOURCES world_frame_test.cpp LABELS "unit;end_to_end")
target_compile_definitions(test_world_frame PRIVATE
  VILOG_WORLD_FRAME_PLUGIN_DIR="${world_frame_plugin_dir}"
  VILOG_WORLD_FRAME_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_include_directories(test_world_frame PRIVATE ${PROJECT_SOURCE_DIR}/tests/end_to_end)
add_dependencies(test_world_frame vilog_test_world_probe vilog_plugin_sim vilog_plugin_folder
                 vilog_plugin_imu vilog_plugin_gnss vilog_plugin_chi2)
