# IG topology on the mav scenario: IMU + GNSS.
include: mav.yaml
sensors:
  cam0: null
  lidar0: null
output: { dir: out/mav_ig }
