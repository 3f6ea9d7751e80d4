# The lidar fixture with the LiDAR clock 8 ms behind (the estimator told it, and estimating it):
# the kit runs every check but the residual at the truth (DESIGN.md: first-order time-offset
# models are exact only at dt = 0; this one compensates exactly, but the kit judges by the rule).
#   vilog check-plugin build/plugins/libvilog_plugin_lidar.so --fixture configs/conformance/lidar_time_offset.yaml
include: lidar.yaml
source:
  truth:
    lidar0: { dt_s: -0.008 }
sensors:
  lidar0: { dt: { init_s: -0.008, estimate: true } }
output: { dir: out/conformance_lidar_time_offset }
