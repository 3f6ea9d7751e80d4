# I topology on the mav scenario: IMU dead reckoning alone.
include: mav.yaml
sensors:
  cam0: null
  lidar0: null
  gnss0: null
output: { dir: out/mav_i }
