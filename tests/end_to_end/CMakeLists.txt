# End-to-end runs of the `vilog` program on simulated data (shortened scenarios; the full
# 1200 s runs carry the label `long`, which the default suite and CI leave out).
vilog_add_test(test_end_to_end SOURCES end_to_end_test.cpp LABELS "unit;end_to_end")
add_dependencies(test_end_to_end vilog_plugin_sim vilog_plugin_folder vilog_plugin_imu
                 vilog_plugin_gnss vilog_plugin_chi2 vilog_plugin_keep_all)

# The IG estimator at start headings 0, 37, 180 and -100 deg (urban 300 s each).
vilog_add_test(test_start_heading SOURCES start_heading_test.cpp LABELS "unit;end_to_end")
add_dependencies(test_start_heading vilog_plugin_sim vilog_plugin_imu vilog_plugin_gnss
                 vilog_plugin_chi2)

# The issue's accuracy goals on the full scenario: not part of the default suite.
add_test(NAME long.urban_ig_1200s
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_goal.sh $<TARGET_FILE:vilog>
          ${PROJECT_SOURCE_DIR}/configs/sim/urban_ig.yaml ${CMAKE_CURRENT_BINARY_DIR}/urban_ig_1200
          0.10 0.3)
set_tests_properties(long.urban_ig_1200s PROPERTIES LABELS long TIMEOUT 3600)
# mav with IG (the issue asks for the figure, sets no goal; it is in docs/benchmarks.md).
add_test(NAME long.mav_ig_150s
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_goal.sh $<TARGET_FILE:vilog>
          ${PROJECT_SOURCE_DIR}/configs/sim/mav_ig.yaml ${CMAKE_CURRENT_BINARY_DIR}/mav_ig_150
          0.10 1.0)
set_tests_properties(long.mav_ig_150s PROPERTIES LABELS long TIMEOUT 3600)

# The elastic behaviour of `vilog run` (chi2 culling of multipath fixes against the simulator's
# outlier list, keep_all as the baseline, an IMU-bridged GNSS outage).
vilog_add_test(test_elastic SOURCES elastic_test.cpp LABELS "unit;end_to_end")
add_dependencies(test_elastic vilog_plugin_sim vilog_plugin_imu vilog_plugin_gnss
                 vilog_plugin_chi2 vilog_plugin_keep_all)

# The active topology under fast keyframes (no flicker between 1 Hz fixes; I in an outage).
vilog_add_test(test_topology SOURCES topology_test.cpp LABELS "unit;end_to_end")
add_dependencies(test_topology vilog_plugin_sim vilog_plugin_imu vilog_plugin_gnss
                 vilog_plugin_chi2)

# The I topology from the static start (its drift with the zero-velocity/zero-rotation updates).
vilog_add_test(test_imu_only SOURCES imu_only_test.cpp LABELS "unit;end_to_end")
add_dependencies(test_imu_only vilog_plugin_sim vilog_plugin_imu vilog_plugin_chi2)

# The LI topology (LiDAR and IMU) on urban 120 s: drift within issue 11's required 1 % of the
# distance, the LiDAR active while driving. Not instrumented (not `unit`): too slow under the
# sanitizers.
vilog_add_test(test_lidar_only SOURCES lidar_only_test.cpp LABELS end_to_end)
add_dependencies(test_lidar_only vilog_plugin_sim vilog_plugin_imu vilog_plugin_lidar
                 vilog_plugin_chi2)
# Issue 11's required LI drift (1 % of the distance) on urban 1200 s, seeds 1-3 (label `long`).
vilog_add_test(test_lidar_only_seeds SOURCES lidar_only_seeds_test.cpp LABELS long)
add_dependencies(test_lidar_only_seeds vilog_plugin_sim vilog_plugin_imu vilog_plugin_lidar
                 vilog_plugin_chi2)
# The LiDAR plugin's threads: one and two write the same run (urban LI 40 s). Not `unit`.
vilog_add_test(test_lidar_threads SOURCES lidar_threads_test.cpp LABELS end_to_end)
add_dependencies(test_lidar_threads vilog_plugin_sim vilog_plugin_imu vilog_plugin_lidar
                 vilog_plugin_chi2)
# The LiDAR-IMU extrinsic from 5 cm / 2 deg off on mav with attitude sweeps (60 s). Not `unit`.
vilog_add_test(test_lidar_extrinsic SOURCES lidar_extrinsic_test.cpp LABELS end_to_end)
add_dependencies(test_lidar_extrinsic vilog_plugin_sim vilog_plugin_imu vilog_plugin_lidar
                 vilog_plugin_chi2)
# The LiDAR's faults (1 % spurious returns, two moving objects) against the clean run (label `long`).
vilog_add_test(test_lidar_faults SOURCES lidar_faults_test.cpp LABELS long)
add_dependencies(test_lidar_faults vilog_plugin_sim vilog_plugin_imu vilog_plugin_lidar
                 vilog_plugin_gnss vilog_plugin_chi2)
# The LiDAR's time offset over 3 seeds × 4 stamp shifts, LIG urban 130 s each (label `long`).
vilog_add_test(test_lidar_time_offset_sweep SOURCES lidar_time_offset_sweep_test.cpp LABELS long)
add_dependencies(test_lidar_time_offset_sweep vilog_plugin_sim vilog_plugin_imu vilog_plugin_lidar
                 vilog_plugin_gnss vilog_plugin_chi2)

# The VI topology (camera and IMU) on urban 120 s: the camera holds the drift, is active while
# driving, finds its offset. Not instrumented (not `unit`).
vilog_add_test(test_visual_inertial SOURCES visual_inertial_test.cpp LABELS end_to_end)
add_dependencies(test_visual_inertial vilog_plugin_sim vilog_plugin_imu vilog_plugin_camera
                 vilog_plugin_chi2)
# Issue 12's required VI drift (1 % of the distance) on urban 1200 s, seeds 1-3 (label `long`).
vilog_add_test(test_visual_inertial_seeds SOURCES visual_inertial_seeds_test.cpp LABELS long)
add_dependencies(test_visual_inertial_seeds vilog_plugin_sim vilog_plugin_imu vilog_plugin_camera
                 vilog_plugin_chi2)

# Every usage line the configs show in their comments runs as written (shortened to 20 s).
add_test(NAME end_to_end.config_usage_lines
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/config_usage_lines.sh $<TARGET_FILE:vilog>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/config_usage_lines)
set_tests_properties(end_to_end.config_usage_lines PROPERTIES LABELS end_to_end TIMEOUT 600)

# Calibration observability with the real plugins (the GNSS lever arm's z held on the ground).
vilog_add_test(test_observability SOURCES observability_test.cpp LABELS "unit;end_to_end")
add_dependencies(test_observability vilog_plugin_sim vilog_plugin_imu vilog_plugin_gnss
                 vilog_plugin_chi2)
# The same over ten 1200 s noise draws (label `long`).
vilog_add_test(test_observability_seeds SOURCES observability_seeds_test.cpp LABELS long)
add_dependencies(test_observability_seeds vilog_plugin_sim vilog_plugin_imu vilog_plugin_gnss
                 vilog_plugin_chi2)

# The camera's time offset: a step on mav, per-keyframe offsets against one shared offset
# (two 40 s runs). Not instrumented (not `unit`).
vilog_add_test(test_camera_time_offset SOURCES camera_time_offset_test.cpp LABELS end_to_end)
add_dependencies(test_camera_time_offset vilog_plugin_sim vilog_plugin_imu vilog_plugin_camera
                 vilog_plugin_chi2)
# Its accuracy on urban VIG, 3 seeds × 4 offsets of 130 s (label `long`: ~15 min on 2 cores).
vilog_add_test(test_camera_time_offset_sweep SOURCES camera_time_offset_sweep_test.cpp LABELS long)
add_dependencies(test_camera_time_offset_sweep vilog_plugin_sim vilog_plugin_imu vilog_plugin_camera
                 vilog_plugin_gnss vilog_plugin_chi2)

# The camera's faults against the elastic policy (issue 12): wrong frames degraded whole, single
# jumped tracks culled one by one, few clean factors culled (urban VI 60 s, culling.csv against
# the simulator's fault list). Not instrumented (not `unit`).
vilog_add_test(test_camera_culling SOURCES camera_culling_test.cpp LABELS end_to_end)
add_dependencies(test_camera_culling vilog_plugin_sim vilog_plugin_imu vilog_plugin_camera
                 vilog_plugin_chi2)

# The camera's darkness and loss (issue 12): V inactive in the interval (VI -> I), the estimate
# going on, V back without a jump (urban VI 60 s). Not instrumented (not `unit`).
vilog_add_test(test_camera_outage SOURCES camera_outage_test.cpp LABELS end_to_end)
add_dependencies(test_camera_outage vilog_plugin_sim vilog_plugin_imu vilog_plugin_camera
                 vilog_plugin_chi2)

# The camera-IMU extrinsic from 5 cm / 2° off on mav VI (60 s): every component found.
vilog_add_test(test_camera_extrinsic SOURCES camera_extrinsic_test.cpp LABELS end_to_end)
add_dependencies(test_camera_extrinsic vilog_plugin_sim vilog_plugin_imu vilog_plugin_camera
                 vilog_plugin_chi2)

# VI on rendered images (the OpenCV tracker on the simulator's frames) against feature frames,
# mav 60 s (label `long`: rendering takes ~6 min on 2 cores).
vilog_add_test(test_camera_images SOURCES camera_images_test.cpp LABELS long)
add_dependencies(test_camera_images vilog_plugin_sim vilog_plugin_imu vilog_plugin_camera
                 vilog_plugin_chi2)

# LVI with the LiDAR's depth as the camera features' prior against triangulation only (urban
# 60 s): the share of features with a prior, their depth error against the simulator's
# landmarks, ATE and drift no worse. Not instrumented (not `unit`): three runs of a minute.
vilog_add_test(test_camera_lidar_depth SOURCES lidar_depth_test.cpp LABELS end_to_end)
add_dependencies(test_camera_lidar_depth vilog_plugin_sim vilog_plugin_imu vilog_plugin_camera
                 vilog_plugin_lidar vilog_plugin_chi2)
