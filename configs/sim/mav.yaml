# Simulated micro air vehicle in a courtyard (~150 s, like NTU VIRAL eee_03): take-off, a
# figure-eight with climbs and descents, fast yaw turns, landing. Same sensor suite as urban.
# This file is the suite: mav_ig.yaml, mav_i.yaml, mav_li.yaml and mav_vi.yaml run it (`vilog
# run` on this file itself: not a working topology yet, as urban.yaml says).
#   vilog sim configs/sim/mav.yaml --out out/mav_data --set source.seed=7
#   vilog run configs/sim/mav_ig.yaml --set source.seed=7
# `mav: {attitude_sweep_deg: 20}` adds ±20 deg roll and pitch sweeps in flight (every extrinsic
# axis excited; without them the attitude follows the thrust, <= 6 deg in cruise):
#   vilog sim configs/sim/mav.yaml --out out/mav_sweeps --set source.mav.attitude_sweep_deg=20
source:
  plugin: sim
  scenario: mav
  duration_s: 150
  seed: 1
  start_heading_deg: 37   # not 0: the estimator has to find the heading (world and flight turn about the start)
  origin: { lat_deg: 1.3430, lon_deg: 103.6800, h_m: 15.0 }
  # The truth (all the simulator reads of each sensor); `sensors:` is the estimator's guess,
  # off as a hand-measured calibration would be (as in urban.yaml).
  truth:
    imu0: { rate_hz: 200 }
    cam0:
      rate_hz: 10
      intrinsics: { fx: 1064.8950, fy: 1065.2546, cx: 801.4049, cy: 624.6878, width: 1600, height: 1200,
                    distortion: [-0.1516, 0.0942, 0.000169, -0.000142, -0.0229] }
      T_b_c: { matrix: [[0.00549192, -0.00206914, 0.99998278, 0.09],
                        [0.99998051, -0.00295932, -0.00549803, -0.2],
                        [0.00297065, 0.99999348, 0.00205284, -0.054],
                        [0.0, 0.0, 0.0, 1.0]] }
      dt_s: 0.015
    lidar0:
      rate_hz: 10
      T_b_l: { matrix: [[0.99993817, -0.00770257, -0.00802099, 0.042],
                        [-0.0077132, -0.99996941, -0.00129509, -0.018],
                        [-0.00801077, 0.00135687, -0.99996699, -0.063],
                        [0.0, 0.0, 0.0, 1.0]] }
      dt_s: -0.008
    gnss0: { rate_hz: 1, lever_arm: [0.0, -0.07, -0.365] }
  lidar: { beams: 16, columns: 1024 }
  gnss: { phase_s: 0.37 }
estimator: { window: 20, lm_iterations: [4, 6], marginalize: true }
policy: { plugin: chi2, confidence: 0.99, frame_reject_ratio: 0.5 }
sensors:
  imu0: { plugin: imu, topic: /imu, rate_hz: 200 }
  cam0:
    plugin: camera
    topic: /cam0
    rate_hz: 10
    intrinsics: { fx: 1064.8950, fy: 1065.2546, cx: 801.4049, cy: 624.6878, width: 1600, height: 1200,
                  distortion: [-0.1516, 0.0942, 0.000169, -0.000142, -0.0229] }
    # the truth + (2, -2, 2) cm, rotated by (0.5, -0.5, 0.5) deg (left, about b's axes)
    T_b_c: { matrix: [[-0.00329853, -0.01073122, 0.99993698, 0.11],
                      [0.99992603, -0.01174141, 0.00317248, -0.22],
                      [0.01170662, 0.99987348, 0.01076916, -0.034],
                      [0.0, 0.0, 0.0, 1.0]] }
    dt: { init_s: 0.0, estimate: true }                                 # truth 0.015 s
  lidar0:
    plugin: lidar
    topic: /points
    rate_hz: 10
    # the truth + (-2, 2, 2) cm, rotated by (-0.5, 0.5, 0.5) deg (left, about b's axes)
    T_b_l: { matrix: [[0.99986002, 0.00107393, -0.01669698, 0.022],
                      [0.00090488, -0.99994829, -0.01012878, 0.002],
                      [-0.01670699, 0.01011225, -0.99980929, -0.043],
                      [0.0, 0.0, 0.0, 1.0]] }
    dt: { init_s: 0.0, estimate: true }                                 # truth -0.008 s
  gnss0:
    plugin: gnss
    topic: /fix
    rate_hz: 1
    lever_arm: [0.02, -0.05, -0.345]   # the truth + (2, 2, 2) cm
    estimate_lever_arm: true
    lever_arm_sigma_m: 0.02            # as well as a tape measure knows it (the guess's error)
    origin: { lat_deg: 1.3430, lon_deg: 103.6800, h_m: 15.0 }   # = source.origin
    # The courtyard flight spans 17-25 m horizontally, depending on the seed: the default 20 m of
    # track before the heading alignment (a ground vehicle's) is never reached on some seeds
    # (seeds 2 and 3 stayed IMU-only at 17.4 m); 10 m make the yaw observable to ~0.3 deg here.
    heading_min_track_m: 10
output: { dir: out/sim_mav }
