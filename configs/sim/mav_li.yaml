# LI topology on the mav scenario: IMU + LiDAR (camera and GNSS removed from the suite).
#   vilog run configs/sim/mav_li.yaml
include: mav.yaml
estimator: { keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 } }
sensors:
  cam0: null
  gnss0: null
  lidar0: { keyframe_every: 2 }
output: { dir: out/mav_li }
