# VI topology on the mav scenario: IMU + camera (LiDAR and GNSS removed from the suite).
#   vilog run configs/sim/mav_vi.yaml --set source.duration_s=60
include: mav.yaml
estimator: { keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 } }
# Without GNSS nothing observes the yaw: the first keyframe's yaw prior fixes that gauge, as in
# mav_li.yaml.
sensors:
  imu0: { initial_sigma: { yaw_deg: 0.01 } }
  lidar0: null
  gnss0: null
  cam0: { keyframe_every: 2, pixel_sigma_px: 0.7 }
output: { dir: out/mav_vi }
