# Conformance fixture of the imu plugin (DESIGN.md, "Conformance kit"): a short noise-free
# simulated stream of the urban scenario (a static start, then driving), the IMU alone. The kit
# runs it through the production estimator and checks every factor the IMU emits (pre-integration,
# the initial prior, the zero-velocity and zero-rotation factors of the static start) at the
# simulator's truth:
#   vilog check-plugin build/plugins/libvilog_plugin_imu.so --fixture configs/conformance/imu.yaml
source:
  plugin: sim
  scenario: urban
  duration_s: 25
  seed: 1
  speed_profile: speed_profile.txt   # 33 m straight: rest, accelerate, cruise, stop
  noise: false                 # no noise and no bias: the truth is a consistent point
  origin: { lat_deg: 30.528, lon_deg: 114.356, h_m: 20.0 }
estimator: { window: 10 }      # keyframes leave the window: marginalisation is exercised
policy: { plugin: keep_all }
sensors:
  imu0: { plugin: imu, topic: /imu, rate_hz: 200 }
output: { dir: out/conformance_imu }
