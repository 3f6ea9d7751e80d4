# LIG topology on the urban scenario: IMU + LiDAR + GNSS (camera removed from the suite).
#   vilog run configs/sim/urban_lig.yaml --set source.duration_s=300
include: urban.yaml
estimator: { keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 } }
sensors:
  cam0: null
  lidar0: { keyframe_every: 2 }
output: { dir: out/urban_lig }
