# camera: the visual estimation plugin (issue 12) over feature frames (tracks with ids, distorted
# pixels, pixel velocities). No OpenCV: tracking on images is a later issue.
include(${CMAKE_CURRENT_SOURCE_DIR}/factor.cmake)
