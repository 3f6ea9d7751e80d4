# Conformance fixture of the gnss plugin (DESIGN.md, "Conformance kit"): a short noise-free
# simulated stream of the urban scenario, the in-tree IMU and the GNSS receiver under test, the
# estimator told the true calibration, every true time offset 0. The kit runs it through the
# production estimator and checks every factor the receiver emits, at the simulator's truth:
#   vilog check-plugin build/plugins/libvilog_plugin_gnss.so --fixture configs/conformance/gnss.yaml
# The simulator serves only the in-tree plugin names (imu, camera, lidar, gnss). For a GNSS
# plugin of your own, write this fixture's data once and read it with the folder source:
#   vilog sim configs/conformance/gnss.yaml --out DIR
#   source: { plugin: folder, path: DIR }, and `plugin: <yours>` for gnss0
source:
  plugin: sim
  scenario: urban
  duration_s: 25
  seed: 1
  speed_profile: speed_profile.txt   # 33 m straight: rest, accelerate, cruise, stop
  noise: false                 # no noise, bias or outlier: the truth is a consistent point
  origin: { lat_deg: 30.528, lon_deg: 114.356, h_m: 20.0 }
  truth:
    gnss0: { rate_hz: 1.0, lever_arm: [0.0, -0.07, -0.365], dt_s: 0.0 }
  gnss: { phase_s: 0.37 }
estimator: { window: 10 }      # keyframes leave the window: marginalisation is exercised
policy: { plugin: keep_all }
sensors:
  imu0: { plugin: imu, topic: /imu, rate_hz: 200 }
  gnss0:
    plugin: gnss
    topic: /fix
    rate_hz: 1
    lever_arm: [0.0, -0.07, -0.365]   # the truth: the lever-arm prior is 0 there too
    estimate_lever_arm: true          # a calibration block, set to its truth by the kit
    dt_s: 0.0
output: { dir: out/conformance_gnss }
