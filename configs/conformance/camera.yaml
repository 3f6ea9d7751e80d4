# Conformance fixture of the camera plugin (DESIGN.md, "Conformance kit"): a short noise-free
# simulated stream of the urban scenario, the in-tree IMU and the camera under test, the
# estimator told the true calibration (extrinsic and per-keyframe time offsets estimated from
# it), every true time offset 0. The kit runs it through the production estimator and checks
# every factor the camera emits (reprojection, offset priors and random walks) at the
# simulator's truth; a feature's truth is its track's landmark (cam0_tracks.csv) seen from its
# anchor keyframe:
#   vilog check-plugin build/plugins/libvilog_plugin_camera.so --fixture configs/conformance/camera.yaml
source:
  plugin: sim
  scenario: urban
  duration_s: 25
  seed: 1
  speed_profile: speed_profile.txt   # 33 m straight: rest, accelerate, cruise, stop
  noise: false                 # no noise, bias or outlier: the truth is a consistent point
  origin: { lat_deg: 30.528, lon_deg: 114.356, h_m: 20.0 }
  truth:
    cam0:
      rate_hz: 10
      intrinsics: { fx: 1064.8950, fy: 1065.2546, cx: 801.4049, cy: 624.6878, width: 1600, height: 1200,
                    distortion: [-0.1516, 0.0942, 0.000169, -0.000142, -0.0229] }
      T_b_c: { matrix: [[0.00549192, -0.00206914, 0.99998278, 0.09], [0.99998051, -0.00295932, -0.00549803, -0.2],
                        [0.00297065, 0.99999348, 0.00205284, -0.054], [0.0, 0.0, 0.0, 1.0]] }
      dt_s: 0.0
  camera: { max_features: 40 }   # enough to check, few enough for the kit's numeric Jacobians
estimator:
  window: 6                    # keyframes leave the window: re-anchoring and marginalisation run
  keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 }
policy: { plugin: keep_all }
sensors:
  imu0: { plugin: imu, topic: /imu, rate_hz: 200 }
  cam0:
    plugin: camera
    topic: /cam0
    intrinsics: { fx: 1064.8950, fy: 1065.2546, cx: 801.4049, cy: 624.6878, width: 1600, height: 1200,
                  distortion: [-0.1516, 0.0942, 0.000169, -0.000142, -0.0229] }
    T_b_c: { matrix: [[0.00549192, -0.00206914, 0.99998278, 0.09], [0.99998051, -0.00295932, -0.00549803, -0.2],
                      [0.00297065, 0.99999348, 0.00205284, -0.054], [0.0, 0.0, 0.0, 1.0]] }
    dt: { init_s: 0.0, estimate: true }
    keyframe_every: 3            # ~3.3 Hz camera keyframes
output: { dir: out/conformance_camera }
