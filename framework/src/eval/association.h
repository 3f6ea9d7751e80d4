#pragma once
#include <cstddef>
#include <vector>

#include "eval/trajectory.h"

namespace vilog::eval {

/// evo's default maximum stamp difference for associating two poses (`--t_max_diff`), seconds.
constexpr double kEvoMaxTimeDiff = 0.01;

/// Which poses of an estimate and a ground truth belong together: estimate[estimate_ids[k]]
/// goes with groundtruth[groundtruth_ids[k]]. Both lists have the same length.
struct Association {
  std::vector<std::size_t> estimate_ids;
  std::vector<std::size_t> groundtruth_ids;
  std::size_t size() const { return estimate_ids.size(); }
};

/// Associates by time stamp exactly as evo's `sync.associate_trajectories(traj_ref, traj_est,
/// max_diff, offset_2=0)` does (reference = ground truth first):
///  - the shorter trajectory is the one searched from: for each of its poses, in order, the pose
///    of the longer trajectory with the nearest stamp (the first one on a tie, numpy's argmin) is
///    taken when |Δt| <= max_diff_s. When both have the same length the estimate searches the
///    ground truth (evo's `snd_longer` is false then).
///  - a pose of the longer trajectory may therefore be used more than once; poses of the shorter
///    one at most once, in their order.
///  - Δt is computed in double-precision seconds, as evo does after reading the files with numpy:
///    each stamp is first rounded to the nearest double of its nine-decimal seconds value, so
///    that ties and the max_diff boundary fall as they fall in evo. (For EuRoC CSV evo divides
///    the double of the integer nanoseconds by 1e9, which can be one ulp — 0.24 µs at Unix-epoch
///    magnitudes — away from that; only a difference within an ulp of max_diff or an exact tie
///    could then be decided otherwise.)
/// Throws vilog::InputError when nothing matches (evo's SyncException), or when stamps go back in
/// time (equal stamps are fine).
Association associateByTime(const Trajectory& estimate, const Trajectory& groundtruth,
                            double max_diff_s = kEvoMaxTimeDiff);

/// KITTI (no stamps): pose i with pose i, as evo requires for `evo_ape kitti`. Throws
/// vilog::InputError when the two trajectories do not have the same number of poses.
Association associateByIndex(const Trajectory& estimate, const Trajectory& groundtruth);
Association associateByIndex(std::size_t num_estimate, std::size_t num_groundtruth);

/// The poses `ids` of `trajectory`, in that order (evo's `reduce_to_ids`).
Trajectory selectPoses(const Trajectory& trajectory, const std::vector<std::size_t>& ids);
PoseMatrices selectPoses(const PoseMatrices& poses, const std::vector<std::size_t>& ids);

/// A stamp in seconds as evo holds it: the double nearest to the exact value t·1e-9 (what numpy
/// makes of the nine-decimal text). vilog::toSeconds multiplies by 1e-9 and can differ by an ulp.
double toEvoSeconds(Timestamp t);

}  // namespace vilog::eval
