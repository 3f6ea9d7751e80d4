# The camera fixture with the camera clock 15 ms behind (urban's true offset; the estimator told
# it, and estimating it per keyframe): keyframes are requested at t_stamp + 15 ms, so the
# factors compensate nothing at the truth, but the kit runs every check but the residual at the
# truth (DESIGN.md: first-order time-offset models are exact only at dt = 0).
#   vilog check-plugin build/plugins/libvilog_plugin_camera.so --fixture configs/conformance/camera_time_offset.yaml
include: camera.yaml
source:
  truth:
    cam0: { dt_s: 0.015 }
sensors:
  cam0: { dt: { init_s: 0.015, estimate: true } }
output: { dir: out/conformance_camera_time_offset }
