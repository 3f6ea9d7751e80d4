# IG topology on the urban scenario: IMU + GNSS only (camera and LiDAR removed from the suite),
# so the simulator does not even generate their streams.
#   vilog run configs/sim/urban_ig.yaml --set source.duration_s=300
include: urban.yaml
# Keyframes at the GNSS epochs, as GNSS/INS smoothers keep their states: the fixes request
# theirs, and max_interval_s (1 s, the fix period) keeps them coming through an outage; the
# motion triggers are set out of reach. With no camera or LiDAR to keep tracked, keyframes
# between the fixes only add windows, and a window of 20 keyframes spanning 20 s holds the yaw
# better (urban 1200 s: 3554 windows -> 1199, ATE 0.037 -> 0.029 m,
# ARE 0.20 -> 0.16 deg, 2.2x less wall time; seeds 2 and 3: ATE 0.073/0.082 -> 0.033/0.035 m).
estimator: { keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 } }
sensors:
  cam0: null
  lidar0: null
output: { dir: out/urban_ig }
