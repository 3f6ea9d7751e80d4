# Two GNSS receivers on the urban IG suite (issue #8): gnss1 is a second antenna 0.5 m to the
# right of gnss0 (the simulator's truth), told correctly to the estimator. gnss0 aligns the
# heading: the run's one world transform, at gnss0's origin; gnss1 joins the ENU world it
# aligned (calibration.csv: gnss1.joined_world = 1, no gnss1.heading_yaw_deg).
#   vilog run tests/world_frame/two_receivers.yaml --set source.duration_s=300
include: ../../configs/sim/urban_ig.yaml
source:
  truth:
    gnss1: { lever_arm: [0.0, 0.43, -0.365], dt_s: 0.0 }
sensors:
  gnss1:
    plugin: gnss
    topic: /fix1
    rate_hz: 1
    lever_arm: [0.0, 0.43, -0.365]
    origin: { lat_deg: 30.528, lon_deg: 114.356, h_m: 20.0 }
output: { dir: out/two_receivers }
