# The gnss fixture with a true receiver clock offset of 50 ms (the estimator told it): the kit
# runs every check but the residual at the truth, which first-order time-offset models (eq. 8,
# 13) meet only at dt = 0.
#   vilog check-plugin build/plugins/libvilog_plugin_gnss.so --fixture configs/conformance/gnss_time_offset.yaml
include: gnss.yaml
source:
  truth:
    gnss0: { dt_s: 0.05 }
sensors:
  gnss0: { dt_s: 0.05 }
output: { dir: out/conformance_gnss_time_offset }
