#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vilog/calibration_observability.h"
#include "vilog/export.h"
#include "vilog/factor.h"
#include "vilog/ids.h"
#include "vilog/pose.h"
#include "vilog/time.h"
#include "vilog/world_frame.h"

namespace vilog {

/// A keyframe of the window: its id and its time on the IMU clock.
struct KeyframeInfo {
  KeyframeId id = kNoKeyframe;
  Timestamp stamp = 0;
};

/// What a sensor plugin may ask of the graph manager.
class VILOG_API GraphAccess {
 public:
  virtual ~GraphAccess();

  /// The keyframe for a measurement at `t` (IMU clock): an existing keyframe within
  /// `tolerance` of t is reused, otherwise one is created at t (its navigation blocks
  /// `nav/<kf>/pose` and `nav/<kf>/speed_bias` initialised by IMU propagation, the IMU factor
  /// across it split). Returns kNoKeyframe when t is before the window or the estimator is not
  /// initialised yet.
  virtual KeyframeId requestNavState(Timestamp t, Timestamp tolerance) = 0;

  /// The window's keyframes, oldest first.
  virtual std::vector<KeyframeInfo> keyframes() const = 0;

  /// One keyframe of the window, or nothing when it is not (or no longer) in it.
  virtual std::optional<KeyframeInfo> keyframe(KeyframeId id) const = 0;

  /// Whether a factor is still in the graph (false once culled, retired or marginalised).
  virtual bool isActive(FactorId id) const = 0;

  /// Whether `sensor`'s frame on `keyframe` was declared degraded by the policy (in this or an
  /// earlier window). A degraded frame stays degraded: the kernel refuses that sensor's later
  /// factors on that keyframe, so a plugin need not offer them.
  virtual bool isDegraded(const std::string& sensor, KeyframeId keyframe) const = 0;

  /// Says that `sensor`'s frame on `keyframe` is degenerate: its factors constrain the pose
  /// poorly along some direction (a LiDAR between two parallel walls: its point-to-plane
  /// information's smallest eigenvalue, in the plugin's scaled units, `smallest_eigenvalue`, is
  /// below the plugin's bound). Degeneracy is not inconsistency: nothing is culled, the frame's
  /// factors stay, and the > 50 % rule does not hear of it. The kernel records the frame in the
  /// `degenerate` column of topology.csv ("L:lidar0@12"), in the row of the window being
  /// emitted, once per (sensor, keyframe). Call it from emit(); a keyframe not in the window is
  /// ignored with a warning. The default (a GraphAccess that keeps no topology) ignores it.
  virtual void flagDegenerate(const std::string& /*sensor*/, KeyframeId /*keyframe*/,
                              double /*smallest_eigenvalue*/) {}

  /// What this window's measurements tell about `sensor`'s calibration (eq. 18: rank, scaled
  /// eigenvalues, the directions the kernel holds in this window), computed after emit() and
  /// before the solve; nothing when the sensor estimates no calibration block or before the
  /// first window.
  virtual std::optional<CalibrationObservability> calibrationObservability(
      const std::string& /*sensor*/) const {
    return std::nullopt;
  }

  /// What the world frame is now (gravity-aligned from the IMU's start, or ENU at an origin).
  virtual WorldFrame worldFrame() const = 0;

  /// Re-expresses the whole estimate in local ENU at `enu_origin`: x_new = T_new_old · x_old for
  /// every keyframe's pose and velocity, and the marginalisation prior's linearisation point and
  /// Jacobian rotated with them, so nothing jumps and nothing is re-initialised; then every
  /// sensor's onWorldTransform(T_new_old) is called (before any later emit), so that a plugin
  /// re-expresses what it keeps in world coordinates. For a GNSS receiver's one-time heading
  /// alignment (the IMU's gravity-aligned frame has an unobservable yaw until the platform
  /// moves). Refused (false, nothing changed):
  ///   - when the world is ENU already (it is aligned once: join it through worldFrame());
  ///   - a rotation that is not about z (by more than 1e-9 rad; only yaw and translation keep
  ///     gravity along z), or a non-finite transform;
  ///   - while a plugin's prior (modality 'P', not the kernel's) on a navigation block is in the
  ///     window (the IMU's initial prior): it is anchored in the old frame and the kernel cannot
  ///     re-express a plugin's factor; once that keyframe is marginalised the prior is part of
  ///     the marginalisation prior, which is re-expressed. Priors that touch no navigation block
  ///     (a lever arm in the body frame, a random walk between two time offsets, a feature's
  ///     depth) do not depend on the world frame and never block it.
  virtual bool transformWorld(const Pose& T_new_old, const GeodeticPoint& enu_origin) = 0;

  /// Declares that the world is ENU at `enu_origin` already, moving nothing (a receiver told
  /// that the estimator's start is in ENU: `align_heading: false`). False when the world is ENU
  /// at another origin already (it keeps that one).
  virtual bool declareWorldEnu(const GeodeticPoint& enu_origin) = 0;
};

/// The unit of change a sensor hands the graph once a window: its new factors, and the factors
/// it retires (e.g. an IMU factor replaced by two when a keyframe splits it). New blocks are
/// created through the StateRegistry before they are used here.
class VILOG_API WindowBatch {
 public:
  virtual ~WindowBatch();
  /// Adds a factor; every block it names must exist. Returns its id.
  virtual FactorId add(std::shared_ptr<const Factor> factor) = 0;
  /// Removes a factor this plugin added earlier (not a cull: nothing is reported).
  virtual void retire(FactorId id) = 0;
};

/// What a plugin says when the oldest keyframe leaves the window (onMarginalize). For each block
/// it owns that is anchored at the leaving keyframe it either re-anchors it (the block stays) or
/// names it for marginalisation with the keyframe (the block and every factor on it go into the
/// prior) — never both for the same block, which would count its information twice.
class VILOG_API MarginalizationBatch {
 public:
  virtual ~MarginalizationBatch();
  /// The keyframe that leaves.
  virtual KeyframeId leaving() const = 0;
  /// Marginalise `block` together with the leaving keyframe.
  virtual void marginalize(const std::string& block) = 0;
  /// Keep `block`, anchored from now on at `new_anchor` (a keyframe that stays).
  virtual void reanchor(const std::string& block, KeyframeId new_anchor) = 0;
  /// Factor changes to make before the Schur complement: a re-anchored block's factors on the
  /// leaving keyframe are retired and re-expressed here, so they do not go into the prior.
  virtual WindowBatch& changes() = 0;
};

}  // namespace vilog
