#pragma once
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vilog/pose.h"
#include "vilog/time.h"

/// Trajectory evaluation equal to evo (github.com/MichaelGrupp/evo, v1.36): file readers and
/// writers, time association, Umeyama alignment, APE and RPE. See docs of each header for the
/// evo function it reproduces.
namespace vilog::eval {

/// One pose of a trajectory: the body pose T_w_b at time stamp `t` (integer nanoseconds).
struct StampedPose {
  Timestamp t = 0;
  Pose T_w_b;
};

/// A trajectory: stamped poses in time order. Stamps never decrease (the readers guarantee it);
/// two poses may share a stamp, as in some recorded files evo reads and keeps.
using Trajectory = std::vector<StampedPose>;

/// Poses as evo holds them for its metrics (`poses_se3`): 4×4 matrices [R p; 0 1]. From a
/// quaternion R is orthonormal; a KITTI file's R is kept as written. evo does not
/// re-orthonormalise KITTI matrices, and at the 7 significant digits of KITTI's ground truth that
/// moves RPE and rotation errors by up to 1e-5 relative, so the metrics work on these matrices.
using PoseMatrices = std::vector<Eigen::Matrix4d>;

/// A pose as a 4×4 matrix (R from the normalised quaternion, as evo's quaternion_matrix).
Eigen::Matrix4d poseMatrix(const Pose& T);
/// poseMatrix of every pose.
PoseMatrices toPoseMatrices(const Trajectory& trajectory);

/// The trajectory file formats `vilog eval` reads, named as evo's subcommands name them.
///  - kTum:   one pose a line, `t x y z qx qy qz qw` (seconds, metres, Hamilton quaternion with w
///            last), `#` comment lines and blank lines ignored, any decimal or exponent notation.
///  - kKitti: one pose a line, 12 numbers: the row-major 3x4 matrix [R | p]; no stamps. The reader
///            gives pose i the stamp i seconds (0, 1, 2 …) so that stamps increase; KITTI pairs
///            are matched by index, never by stamp.
///  - kEuroc: EuRoC `state_groundtruth_estimate0/data.csv`: `t[ns], px, py, pz, qw, qx, qy, qz,
///            ...` (further columns ignored), `#` header line. Only ground truth comes in this
///            format; the estimate that goes with it is TUM (as with `evo_ape euroc GT EST`).
enum class TrajectoryFormat { kTum, kKitti, kEuroc };

/// "tum", "kitti" or "euroc"; throws std::invalid_argument naming the text otherwise.
TrajectoryFormat parseTrajectoryFormat(const std::string& name);
/// The inverse of parseTrajectoryFormat.
std::string formatName(TrajectoryFormat format);

/// Readers. `name` is what error messages call the source (normally the file name). Every error —
/// a missing or empty file, a malformed line, a number that is not finite, a zero quaternion, a
/// stamp before the previous one — throws vilog::InputError whose message starts "name:line: ".
/// Quaternions are normalised, as evo's quaternion_matrix does.
Trajectory readTumTrajectory(const std::string& path);
Trajectory readTumTrajectory(std::istream& in, const std::string& name);
Trajectory readKittiTrajectory(const std::string& path);
Trajectory readKittiTrajectory(std::istream& in, const std::string& name);
/// A KITTI file's poses with the matrices exactly as written (what evo computes with).
PoseMatrices readKittiPoseMatrices(const std::string& path);
PoseMatrices readKittiPoseMatrices(std::istream& in, const std::string& name);
/// The trajectory of KITTI pose matrices: stamps 0, 1, 2 … s, rotations re-orthonormalised.
Trajectory kittiTrajectory(const PoseMatrices& poses);
Trajectory readEurocGroundTruth(const std::string& path);
Trajectory readEurocGroundTruth(std::istream& in, const std::string& name);
/// Dispatches on `format`.
Trajectory readTrajectory(const std::string& path, TrajectoryFormat format);

/// Writes TUM lines `t x y z qx qy qz qw`: the stamp in seconds with exactly nine decimals
/// (vilog::formatSeconds, never exponent notation), the other values fixed with nine decimals.
/// No header line, so that evo and every other TUM reader accept the file.
void writeTumTrajectory(const Trajectory& trajectory, std::ostream& out);
/// Writes to a file; throws vilog::InputError when the file cannot be written.
void writeTumTrajectory(const Trajectory& trajectory, const std::string& path);

/// Parses a stamp in seconds written in decimal or exponent notation ("1403715529.112143517",
/// "1.403715529112143517e+09") into nanoseconds exactly (rounded to the nearest nanosecond beyond
/// nine decimals), without going through a double. Throws std::invalid_argument otherwise.
Timestamp parseStampSeconds(const std::string& text);

}  // namespace vilog::eval
