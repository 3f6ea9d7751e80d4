# The mav scenario with rendered images instead of feature frames (source.camera.output: images):
# 60 s (take-off at 3 s, landing from 52 s; a shorter duration_s flies a shorter figure-eight) of
# 8-bit 1600x1200 frames at 10 Hz ray-cast from the textured courtyard, beside IMU, LiDAR and GNSS;
# each frame's truth (landmark pixels, depth, flow) in cam0_image_truth.csv (docs/dataset_format.md).
# About 0.5 s of CPU a frame (docs/benchmarks.md, "Rendered images"): ~5 min for the 600 frames.
# The whole flight:  vilog sim on this file with --out DIR (no other option); the same as mav.yaml
# with --set source.camera.output=images --set source.duration_s=60. In flight only, from 19 s on:
#   vilog sim configs/sim/mav_images.yaml --out out/mav_images --set source.start_s=19
# The estimator's camera plugin takes feature frames: a run on these images needs the image
# tracker (issue 13, its second part).
include: mav.yaml
source:
  duration_s: 60
  camera:
    output: images
    exposure_noise: 2.0   # grey levels (of 255), Gaussian per pixel
output: { dir: out/sim_mav_images }
