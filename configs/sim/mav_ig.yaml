# IG topology on the mav scenario: IMU + GNSS.
include: mav.yaml
# Keyframes at the GNSS epochs, as GNSS/INS smoothers keep their states: the fixes request
# theirs, and max_interval_s (1 s, the fix period) keeps them coming through an outage; the
# motion triggers are set out of reach. With no camera or LiDAR to keep tracked, keyframes
# between the fixes only add windows, and a window of 20 keyframes spanning 20 s holds the yaw
# better (mav 150 s: 801 windows -> 153, ATE 0.037 -> 0.022 m).
estimator:
  keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 }
  # The lever arm is estimated from the suite's guess (2 cm off, prior sigma 2 cm); the MAV's
  # tilts observe every axis. hold_below as in urban_ig.yaml: a window's information over the
  # 2 cm prior's, 4e-4, releases what the flight observes (mav 150 s, seeds 1-5: ATE 0.038 m mean
  # against 0.043 m with the guess held; docs/benchmarks.md, "Calibration guesses").
  calibration: { hold_below: 4.0e-4 }
sensors:
  cam0: null
  lidar0: null
output: { dir: out/mav_ig }
