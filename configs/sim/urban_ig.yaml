# IG topology on the urban scenario: IMU + GNSS only (camera and LiDAR removed from the suite),
# so the simulator does not even generate their streams.
#   vilog run configs/sim/urban_ig.yaml --set source.duration_s=300
include: urban.yaml
sensors:
  cam0: null
  lidar0: null
output: { dir: out/urban_ig }
