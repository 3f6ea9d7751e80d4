# Simulated ground vehicle in a grid of city blocks (~1.5 km in 1200 s, the length and duration
# of the paper's building00), speed = the real i2Nav-Robot street00 odometer profile (built into
# the sim plugin from street00_speed_10hz.txt beside this file). Sensor suite of the i2Nav-Robot:
# ADIS16465 IMU (front-right-down body), left camera, AT128-mounted LiDAR pose, GNSS antenna.
# This file is the suite: the topology files beside it (urban_ig.yaml, urban_i.yaml,
# urban_li.yaml, urban_lig.yaml, urban_vi.yaml, urban_vig.yaml) run it. With all four sensors it
# is the simulator's full data set; `vilog run` on this file itself is not a working topology
# yet: with the LiDAR's default keyframe_every 1 no window is solved before the data end (its
# sweep waiting for the IMU always holds the newest keyframe back; docs/benchmarks.md).
#   vilog sim configs/sim/urban.yaml --out out/urban_data --set source.duration_s=60 --set source.seed=7
#   vilog run configs/sim/urban_ig.yaml --set source.duration_s=60 --set source.seed=7
source:
  plugin: sim
  scenario: urban
  duration_s: 1200
  seed: 1
  speed_scale: 1.0
  start_heading_deg: 37   # not 0: the estimator has to find the heading (world and route turn about the start)
  origin: { lat_deg: 30.528, lon_deg: 114.356, h_m: 20.0 }
  # The truth the estimator has to find, and all the simulator reads of each sensor (rate,
  # intrinsics, calibration): `sensors:` below is only the estimator's guess, and differs from
  # this as a hand-measured calibration would (extrinsics ~2 cm and 0.5 deg on every axis, the
  # lever arm 2 cm on every axis, time offsets 0).
  truth:
    imu0: { rate_hz: 200 }
    cam0:
      rate_hz: 10
      intrinsics: { fx: 1064.8950, fy: 1065.2546, cx: 801.4049, cy: 624.6878, width: 1600, height: 1200,
                    distortion: [-0.1516, 0.0942, 0.000169, -0.000142, -0.0229] }
      T_b_c:   # i2Nav-Robot camera.left.T_imu_cam
        matrix: [[0.00549192, -0.00206914, 0.99998278, 0.09],
                 [0.99998051, -0.00295932, -0.00549803, -0.2],
                 [0.00297065, 0.99999348, 0.00205284, -0.054],
                 [0.0, 0.0, 0.0, 1.0]]
      dt_s: 0.015
    lidar0:
      rate_hz: 10
      T_b_l:   # i2Nav-Robot lidar.at128.T_lidar_imu (LiDAR to IMU despite the name)
        matrix: [[0.99993817, -0.00770257, -0.00802099, 0.042],
                 [-0.0077132, -0.99996941, -0.00129509, -0.018],
                 [-0.00801077, 0.00135687, -0.99996699, -0.063],
                 [0.0, 0.0, 0.0, 1.0]]
      dt_s: -0.008
    gnss0: { rate_hz: 1, lever_arm: [0.0, -0.07, -0.365], dt_s: 0.0 }   # i2Nav-Robot adis16465.gnss_lever
  camera: { pixel_noise_px: 0.7, darkness: [[820.0, 835.0]] }
  lidar: { beams: 16, columns: 1024 }
  gnss: { phase_s: 0.37, outlier_rate: 0.01, outages: [[450.0, 480.0]] }
estimator: { window: 20, lm_iterations: [4, 6], marginalize: true }
policy: { plugin: chi2, confidence: 0.99, frame_reject_ratio: 0.5 }
sensors:
  imu0:
    plugin: imu
    topic: /imu
    rate_hz: 200
  cam0:
    plugin: camera
    topic: /cam0
    rate_hz: 10
    intrinsics: { fx: 1064.8950, fy: 1065.2546, cx: 801.4049, cy: 624.6878, width: 1600, height: 1200,
                  distortion: [-0.1516, 0.0942, 0.000169, -0.000142, -0.0229] }
    T_b_c:   # the truth + (2, -2, 2) cm, rotated by (0.5, -0.5, 0.5) deg (left, about b's axes)
      matrix: [[-0.00329853, -0.01073122, 0.99993698, 0.11],
               [0.99992603, -0.01174141, 0.00317248, -0.22],
               [0.01170662, 0.99987348, 0.01076916, -0.034],
               [0.0, 0.0, 0.0, 1.0]]
    dt: { init_s: 0.0, estimate: true }   # truth 0.015 s
  lidar0:
    plugin: lidar
    topic: /points
    rate_hz: 10
    T_b_l:   # the truth + (-2, 2, 2) cm, rotated by (-0.5, 0.5, 0.5) deg (left, about b's axes)
      matrix: [[0.99986002, 0.00107393, -0.01669698, 0.022],
               [0.00090488, -0.99994829, -0.01012878, 0.002],
               [-0.01670699, 0.01011225, -0.99980929, -0.043],
               [0.0, 0.0, 0.0, 1.0]]
    dt: { init_s: 0.0, estimate: true }   # truth -0.008 s
  gnss0:
    plugin: gnss
    topic: /fix
    rate_hz: 1
    lever_arm: [0.02, -0.05, -0.345]   # the truth + (2, 2, 2) cm
    estimate_lever_arm: true
    lever_arm_sigma_m: 0.02            # as well as a tape measure knows it (the guess's error)
    # The ENU origin of the estimate: the simulator's, so that the unaligned ATE means something
    # (a real robot would say `first_fix` or its site's surveyed point).
    origin: { lat_deg: 30.528, lon_deg: 114.356, h_m: 20.0 }
output: { dir: out/sim_urban }
