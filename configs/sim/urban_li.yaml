# LI topology on the urban scenario: IMU + LiDAR (camera and GNSS removed from the suite).
#   vilog run configs/sim/urban_li.yaml --set source.duration_s=120
include: urban.yaml
# Keyframes at the LiDAR sweeps the plugin selects (every 2nd: 5 Hz, a 20-keyframe window spans
# 4 s); the kernel's own motion triggers out of reach, max_interval_s for the static start.
estimator: { keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 } }
# Without GNSS nothing observes the yaw: the first keyframe's yaw prior fixes that gauge (as
# VINS-Mono fixes the first pose's yaw). With the IMU plugin's default 10 deg the window's yaw
# moved by degrees at rest (urban 60 s: -3.3 deg at 15 s, before the vehicle moves), pushed along
# the unobservable direction by something not yet found (the marginalisation prior is linearised
# once, not at first estimates, which can give it a gradient there); anchored, 0.01 deg at 60 s.
sensors:
  imu0: { initial_sigma: { yaw_deg: 0.01 } }
  cam0: null
  gnss0: null
  lidar0: { keyframe_every: 2 }
output: { dir: out/urban_li }
