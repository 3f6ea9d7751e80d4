# VI topology on the urban scenario: IMU + camera (LiDAR and GNSS removed from the suite). The
# camera's features are triangulated (no LiDAR depth), T_b_c and the per-keyframe offsets
# estimated from the suite's guesses (T_b_c ~2 cm and 0.5 deg off, dt 0 against the true 15 ms).
#   vilog run configs/sim/urban_vi.yaml --set source.duration_s=120
include: urban.yaml
# Keyframes at the camera frames the plugin selects (every 2nd: 5 Hz, a 20-keyframe window spans
# 4 s); the kernel's own motion triggers out of reach, max_interval_s for the static start.
estimator: { keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 } }
# Without GNSS nothing observes the yaw: the first keyframe's yaw prior fixes that gauge, as in
# urban_li.yaml.
sensors:
  imu0: { initial_sigma: { yaw_deg: 0.01 } }
  lidar0: null
  gnss0: null
  cam0: { keyframe_every: 2, pixel_sigma_px: 0.7 }
output: { dir: out/urban_vi }
