# VIG topology on the urban scenario: IMU + camera + GNSS (LiDAR removed from the suite).
#   vilog run configs/sim/urban_vig.yaml --set source.duration_s=120
include: urban.yaml
estimator: { keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 } }
# The yaw gauge fixed at the first keyframe until the GNSS heading alignment, as in urban_lig.yaml.
sensors:
  imu0: { initial_sigma: { yaw_deg: 0.01 } }
  lidar0: null
  cam0: { keyframe_every: 2, pixel_sigma_px: 0.7 }
output: { dir: out/urban_vig }
