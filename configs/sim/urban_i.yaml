# I topology on the urban scenario: IMU dead reckoning alone (for drift figures).
include: urban.yaml
sensors:
  cam0: null
  lidar0: null
  gnss0: null
output: { dir: out/urban_i }
