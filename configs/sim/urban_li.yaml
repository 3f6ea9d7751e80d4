# LI topology on the urban scenario: IMU + LiDAR (camera and GNSS removed from the suite).
#   vilog run configs/sim/urban_li.yaml --set source.duration_s=120
include: urban.yaml
# Keyframes at the LiDAR sweeps the plugin selects (every 2nd: 5 Hz, a 20-keyframe window spans
# 4 s); the kernel's own motion triggers out of reach, max_interval_s for the static start.
estimator: { keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 } }
sensors:
  cam0: null
  gnss0: null
  lidar0: { keyframe_every: 2 }
output: { dir: out/urban_li }
