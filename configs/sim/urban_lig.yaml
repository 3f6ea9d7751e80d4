# LIG topology on the urban scenario: IMU + LiDAR + GNSS (camera removed from the suite).
#   vilog run configs/sim/urban_lig.yaml --set source.duration_s=300
include: urban.yaml
estimator: { keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 } }
# The yaw gauge fixed at the first keyframe as in urban_li.yaml: until the GNSS heading alignment
# nothing observes the yaw, and with the IMU's 10 deg prior the marginalisation let it wander by
# degrees during the static start (urban 120 s: ARE 1.62 deg with 10 deg, 0.35 deg fixed).
sensors:
  imu0: { initial_sigma: { yaw_deg: 0.01 } }
  cam0: null
  lidar0: { keyframe_every: 2 }
output: { dir: out/urban_lig }
