#pragma once
/// @file swing_trajectory_planner.h
/// Swing-foot height references: the v^REF(t) of the swing normal-velocity constraint, paper
/// eq. (8b): v_foot · n̂ − v^REF(t) = 0 for a foot in swing (flat ground, n̂ = e_z).
///
/// Per leg and swing phase [t_lo, t_td] the height reference z(t) is two cubic (Hermite)
/// segments, lift-off → apex → touchdown, as in the reference toolbox's spline CPG:
///   z(t_lo)  = z_lo          ż(t_lo)  = s · v_liftoff      (0.2 m/s)
///   z(t_ap)  = z_lo + s · h  ż(t_ap)  = 0                  (apex at mid-swing, h = 0.1 m)
///   z(t_td)  = z_td          ż(t_td)  = s · v_touchdown    (−0.4 m/s)
/// so z is C¹ (velocity 0 at the apex on both sides). The scaling
///   s = min(1, (t_td − t_lo) / swing_time_scale)
/// (the toolbox's rule) shrinks lift-off/touchdown velocities and swing height of swings
/// shorter than swing_time_scale (0.15 s). Why: a cubic of duration T rising by h with boundary
/// velocity v needs accelerations ~ h/T² + v/T; a 30 ms swing of flying_trot or skipping would
/// need tens of g to rise 10 cm and come back. With h and v scaled by s ∝ T the acceleration
/// grows only like 1/T and the shape of the profile is kept.
///
/// Heights. The first swing of a leg in the window lifts off at the height given for that leg
/// (the foot's height at its last lift-off for a foot already in swing at t0, its current height
/// for a foot in contact) and lands at the ground height given for that leg; later swings of the
/// same leg lift off from that ground height. Outside swings z is the stance height (ground
/// height after a touchdown, lift-off height before the first swing) and ż = 0.
///
/// Open ends. A swing whose lift-off is not in the schedule (started before its first event) is
/// planned as if it lifted off at t0 from the given height; a swing whose touchdown is beyond the
/// schedule's last event lands at max(t1, t_lo) + touchdown_after_horizon (0.2 s), as in the
/// toolbox. GaitSchedule::modeSchedule() extends the schedule so that neither happens for
/// the gait templates except the endless swing of pawup.
///
/// Lifecycle: construct (allocates) → update() once per MPC iteration (no allocation while a
/// leg has at most kReservedSwings swings in the window) → queries (never allocate).

#include <array>
#include <vector>

#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/gait/mode_schedule.h"

namespace legged_nmpc {

class ConfigNode;

/// Settings of the swing planner (defaults = docs/method_notes.md, reference defaults: Swing trajectory).
struct SwingTrajectorySettings {
  double liftoff_velocity = 0.2;         ///< ż at lift-off (m/s), before scaling
  double touchdown_velocity = -0.4;      ///< ż at touchdown (m/s), before scaling; ≤ 0
  double swing_height = 0.1;             ///< apex above the lift-off height (m), before scaling
  double swing_time_scale = 0.15;        ///< swings shorter than this are scaled down (s), > 0
  double touchdown_after_horizon = 0.2;  ///< swing time past t1 for an unscheduled touchdown (s)
  /// k_p of the swing normal-velocity constraint (1/s, ≥ 0): the planned foot velocity is
  /// ż^REF + k_p (z^REF − z_WF), so a foot off its height profile returns to it with time
  /// constant 1/k_p (foot_constraints.h). 0 = the paper's eq. (8b), and the reference
  /// toolbox's ANYmal default ("positionErrorGain 0.0"); config/anymal_c/task.yaml sets the
  /// value this project uses.
  double position_error_gain = 0.0;
};

/// Reads SwingTrajectorySettings from @p node strictly: keys liftoff_velocity,
/// touchdown_velocity, swing_height, swing_time_scale, touchdown_after_horizon,
/// position_error_gain, all required. Throws ConfigError naming the file and key (also for
/// swing_time_scale ≤ 0, touchdown_after_horizon ≤ 0, a negative swing_height or a negative or
/// non-finite position_error_gain).
SwingTrajectorySettings loadSwingTrajectorySettings(const ConfigNode& node);

/// One planned swing of one leg: two cubic Hermite segments joined at the apex.
struct SwingPhase {
  double liftoff_time = 0.0;        ///< t_lo (s)
  double apex_time = 0.0;           ///< t_ap = (t_lo + t_td) / 2 (s)
  double touchdown_time = 0.0;      ///< t_td (s)
  double liftoff_height = 0.0;      ///< z_lo (m)
  double apex_height = 0.0;         ///< z_lo + s·h (m)
  double touchdown_height = 0.0;    ///< z_td (m)
  double liftoff_velocity = 0.0;    ///< s · v_liftoff (m/s)
  double touchdown_velocity = 0.0;  ///< s · v_touchdown (m/s)
  double scaling = 1.0;             ///< s = min(1, (t_td − t_lo) / swing_time_scale)
  bool liftoff_scheduled = true;    ///< false: lift-off was before the schedule, taken at t0
  /// false: touchdown after the schedule, planned touchdown_after_horizon past t1
  bool touchdown_scheduled = true;

  /// Height reference z(t) (m), t ∈ [liftoff_time, touchdown_time].
  double height(double t) const {
    return t < apex_time ? hermite(liftoff_time, apex_time, liftoff_height, liftoff_velocity,
                                   apex_height, 0.0, t, false)
                         : hermite(apex_time, touchdown_time, apex_height, 0.0, touchdown_height,
                                   touchdown_velocity, t, false);
  }
  /// Vertical velocity reference ż(t) (m/s), the v^REF of eq. (8b).
  double velocity(double t) const {
    return t < apex_time ? hermite(liftoff_time, apex_time, liftoff_height, liftoff_velocity,
                                   apex_height, 0.0, t, true)
                         : hermite(apex_time, touchdown_time, apex_height, 0.0, touchdown_height,
                                   touchdown_velocity, t, true);
  }

 private:
  // Cubic Hermite segment on [t0, t1] through (p0, v0) and (p1, v1): value or derivative at t.
  static double hermite(double t0, double t1, double p0, double v0, double p1, double v1,
                        double t, bool derivative) {
    const double h = t1 - t0;
    const double s = (t - t0) / h;
    const double s2 = s * s;
    const double s3 = s2 * s;
    if (!derivative) {
      return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * v0 + (-2 * s3 + 3 * s2) * p1 +
             (s3 - s2) * h * v1;
    }
    return ((6 * s2 - 6 * s) * p0 + (-6 * s2 + 6 * s) * p1) / h + (3 * s2 - 4 * s + 1) * v0 +
           (3 * s2 - 2 * s) * v1;
  }
};

/// Plans the z references of all swing phases in the MPC window (see the file comment).
class SwingTrajectoryPlanner {
 public:
  /// Swings per leg that update() can store without allocating.
  static constexpr int kReservedSwings = 32;

  /// Throws std::invalid_argument for swing_time_scale ≤ 0, touchdown_after_horizon ≤ 0,
  /// swing_height < 0 or a position_error_gain that is negative or not finite.
  explicit SwingTrajectoryPlanner(const SwingTrajectorySettings& settings = {});

  /// Plans every swing phase of @p schedule that overlaps [@p t0, @p t1].
  /// @p liftoff_heights (m, per leg): for a foot in swing at t0 its height at lift-off, else its
  /// current (stance) height. @p ground_heights (m, per leg): the height at which the foot will
  /// touch down (flat ground: the same value for all legs). Throws std::invalid_argument if
  /// t1 < t0.
  void update(const ModeSchedule& schedule, double t0, double t1,
              const std::array<double, kNumLegs>& liftoff_heights,
              const std::array<double, kNumLegs>& ground_heights);
  /// As above on flat ground at the lift-off heights (touchdown height = lift-off height).
  void update(const ModeSchedule& schedule, double t0, double t1,
              const std::array<double, kNumLegs>& liftoff_heights) {
    update(schedule, t0, t1, liftoff_heights, liftoff_heights);
  }

  /// The planned swing of @p leg (0..3) that contains @p t (closed interval), or nullptr if the
  /// foot is in stance at t (or t is outside the planned window).
  const SwingPhase* swingAt(int leg, double t) const;

  /// Height reference z(t) of foot @p leg (m): the swing spline in a swing, the stance height
  /// otherwise.
  double zReference(int leg, double t) const;
  /// Vertical velocity reference ż(t) of foot @p leg (m/s) = v^REF of eq. (8b); 0 in stance.
  double zVelocityReference(int leg, double t) const;
  /// Apex time of the swing of @p leg containing @p t; NaN if the foot is not in swing at t.
  double apexTime(int leg, double t) const;

  /// All planned swings of @p leg, by time.
  const std::vector<SwingPhase>& swings(int leg) const { return swings_[leg]; }
  /// The settings.
  const SwingTrajectorySettings& settings() const { return settings_; }

 private:
  SwingPhase makeSwing(const LegPhase& phase, double t0, double t1, double z_liftoff,
                       double z_ground) const;

  double stanceHeight(int leg, double t) const;

  SwingTrajectorySettings settings_;
  std::array<std::vector<SwingPhase>, kNumLegs> swings_;
  std::array<double, kNumLegs> stance_heights_{};
};

}  // namespace legged_nmpc
