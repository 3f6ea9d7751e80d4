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
estimator:
  keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 }
  # The lever arm is estimated from the suite's guess (2 cm off on every axis, prior sigma 2 cm).
  # On the ground its z trades against every pose's height and is never observed; x and y only
  # across a turn, and weakly: a window's scaled eigenvalues (its information over the prior's)
  # are <= 4e-5 along z, <= 2e-4 on straights and >= 6e-4 (median 2e-3) with a turn in the
  # window (urban 1200 s, seeds 1-10). 4e-4 holds z always and releases x and y in the turns;
  # the default 1 (a window as informative as the prior) never releases them here.
  # urban 1200 s, seeds 1-10: ATE 0.038 m mean against 0.041 m with the guess held and 0.031 m
  # with the truth held; ARE unchanged (docs/benchmarks.md, "Calibration guesses").
  calibration: { hold_below: 4.0e-4 }
sensors:
  cam0: null
  lidar0: null
output: { dir: out/urban_ig }
