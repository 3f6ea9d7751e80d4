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
# The lever arm is told true and held here: with the suite's guess (2 cm off on every axis,
# estimate_lever_arm: true) urban 1200 s seeds 1-3 gave ATE 0.063/0.053/0.050 m (against
# 0.029/0.033/0.035 m), the estimate moved away from the truth (seed 1: [-0.022, -0.120, -0.336]
# from [0.02, -0.05, -0.345]; truth [0, -0.07, -0.365]) and the backend took 15-25x longer
# (median 31-47 ms a window; realtime 20-30x). Held at the 2 cm guess: ATE 0.040 m (2026-12-17,
# start heading 0).
sensors:
  cam0: null
  lidar0: null
  gnss0: { lever_arm: [0.0, -0.07, -0.365], estimate_lever_arm: false }
output: { dir: out/urban_ig }
