# LVI topology on the urban scenario: IMU + camera + LiDAR (GNSS removed from the suite). The
# camera's new features take the LiDAR's depth (the depth_provider service) as their initial
# inverse depth and as a prior with the service's sigma (sensors.cam0.depth_prior: false for
# triangulation only); T_b_c, T_b_l and both offsets estimated from the suite's guesses.
#   vilog run configs/sim/urban_lvi.yaml --set source.duration_s=60 --set source.seed=7
include: urban.yaml
# Keyframes: each sensor selects its own, every 2nd frame (5 Hz each, as urban_vi and urban_li).
# The simulator's camera and LiDAR frames come at the same 10 Hz ticks, but each sensor keys on
# alternate ones, so their keyframes interleave ~0.1 s apart (not shared: 2 ms tolerances) and
# the camera reads a feature's depth off the nearest LiDAR keyframe's map (cam0's
# depth_prior_max_gap_s, 0.15 s). The window holds 10 keyframes a second: window 40 keeps
# urban_vi's 4 s span for the camera's tracks. The LiDAR's default keyframe_every 1 holds every
# window back (urban.yaml's comment). The kernel's own motion triggers out of reach,
# max_interval_s for the static start.
estimator: { window: 40, keyframe: { max_interval_s: 1.0, min_translation_m: 100.0, min_rotation_deg: 90.0 } }
# Without GNSS nothing observes the yaw: the first keyframe's yaw prior fixes that gauge, as in
# urban_vi.yaml and urban_li.yaml.
sensors:
  imu0: { initial_sigma: { yaw_deg: 0.01 } }
  gnss0: null
  # The prior's sigma: the service's (below) and the anchor ray's own direction error, T_b_c's
  # guess being 0.5 deg off per axis (depth_prior_bearing_sigma_deg).
  cam0: { keyframe_every: 2, pixel_sigma_px: 0.7, depth_prior_bearing_sigma_deg: 0.5 }
  # The depth's sigma takes the guess's T_b_l error in (2 cm, 0.5 deg per axis): with the fit's
  # alone only ~9 % of the answers are within 3 sigma of the truth (docs/benchmarks.md, the LiDAR's
  # depth service), and a prior that sure of a wrong depth would pull the features off.
  lidar0: { keyframe_every: 2, depth: { extrinsic_sigma_m: 0.02, extrinsic_sigma_deg: 0.5 } }
output: { dir: out/urban_lvi }
