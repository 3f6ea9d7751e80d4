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
# The lever arm is told true and held here. With the suite's guess (2 cm off on every axis) and
# estimate_lever_arm: true the kernel holds it in every window (a window's own fixes observe x
# and y only across a turn, scaled eigenvalues 0.02-0.27 < hold_below 1; z never), so it stays
# at the guess: urban 1200 s ATE 0.040 m as when held at the guess, against 0.029 m with the
# truth. Released in the turns (hold_below: 0.01) it lands 2-5 cm from the truth, as 8 turns
# and 5 cm fixes allow (the estimator's own sigma after 1200 s: 2 cm), and ATE is 0.05-0.06 m.
# Measurements and commands: docs/benchmarks.md, "Calibration guesses" (2026-12-17).
sensors:
  cam0: null
  lidar0: null
  gnss0: { lever_arm: [0.0, -0.07, -0.365], estimate_lever_arm: false }
output: { dir: out/urban_ig }
