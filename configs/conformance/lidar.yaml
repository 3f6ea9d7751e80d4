# Conformance fixture of the lidar plugin (DESIGN.md, "Conformance kit"): a short noise-free
# simulated stream of the urban scenario, the in-tree IMU and the LiDAR under test, the estimator
# told the true calibration (extrinsic and time offset estimated from it), every true time
# offset 0. The kit runs it through the production estimator and checks every factor the LiDAR
# emits, at the simulator's truth:
#   vilog check-plugin build/plugins/libvilog_plugin_lidar.so --fixture configs/conformance/lidar.yaml
source:
  plugin: sim
  scenario: urban
  duration_s: 25
  seed: 1
  speed_profile: speed_profile.txt   # 33 m straight: rest, accelerate, cruise, stop
  noise: false                 # no noise, bias or outlier: the truth is a consistent point
  origin: { lat_deg: 30.528, lon_deg: 114.356, h_m: 20.0 }
  truth:
    lidar0:
      rate_hz: 10
      T_b_l: { matrix: [[0.99993817, -0.00770257, -0.00802099, 0.042], [-0.0077132, -0.99996941, -0.00129509, -0.018],
                     [-0.00801077, 0.00135687, -0.99996699, -0.063], [0.0, 0.0, 0.0, 1.0]] }
      dt_s: 0.0
  lidar: { beams: 16, columns: 1024 }
estimator:
  window: 6                    # keyframes leave the window: marginalisation is exercised
  keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 }
policy: { plugin: keep_all }
sensors:
  imu0: { plugin: imu, topic: /imu, rate_hz: 200 }
  lidar0:
    plugin: lidar
    topic: /points
    T_b_l: { matrix: [[0.99993817, -0.00770257, -0.00802099, 0.042], [-0.0077132, -0.99996941, -0.00129509, -0.018],
                   [-0.00801077, 0.00135687, -0.99996699, -0.063], [0.0, 0.0, 0.0, 1.0]] }
    dt: { init_s: 0.0, estimate: true }
    keyframe_every: 5            # 2 Hz LiDAR keyframes
    max_points_per_pair: 20      # enough to check, few enough for the kit's numeric Jacobians
    plane_max_distance_m: 0.005  # noise-free: only planes that are planes (see truthResidualTolerance)
output: { dir: out/conformance_lidar }
