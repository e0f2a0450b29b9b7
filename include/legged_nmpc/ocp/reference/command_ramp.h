#pragma once
/// @file command_ramp.h
/// The velocity command, and its acceleration-limited ramp toward a requested command.
///
/// A requested command is a step; a robot cannot follow one (a 1 m/s, 1 rad/s reversal asked
/// at once made the MPC plan a full reversal within its first swing and the trot fell). So the
/// command the reference tracks approaches the requested one along the straight line between
/// them with bounded acceleration, the linear part (v_x, v_y) and the yaw rate separately:
///
///   Δv = v_target − v_start (2-vector),  T_v = |Δv| / a_lin,
///   v(τ) = v_start + Δv · min(τ / T_v, 1)         (|dv/dτ| = a_lin until τ = T_v, then target)
///   ω(τ) = ω_start + Δω · min(τ / T_ω, 1),  T_ω = |Δω| / a_yaw.
///
/// The Mpc steps its tracked command by one such ramp over the time since its previous update;
/// the reference generator uses the same ramp over the horizon, so the plan sees the rest of
/// the ramp coming and the next update's reference continues it. Limiting the 2-vector (and
/// not v_x and v_y each) keeps the direction of the change: both components reach the target
/// together. An infinite acceleration is a step (T = 0: the target at once, as without a ramp).

#include <algorithm>
#include <cmath>
#include <limits>

namespace legged_nmpc {

/// A velocity command in the heading frame.
struct VelocityCommand {
  double forward = 0.0;   ///< v_x (m/s)
  double lateral = 0.0;   ///< v_y (m/s)
  double yaw_rate = 0.0;  ///< ω_z (rad/s)
};

/// Bounds on the rate of change of a tracked command (> 0; +∞ = no bound, a step).
struct CommandAcceleration {
  /// Bound on |d/dt (v_x, v_y)| (m/s²), the heading-frame linear velocity as a 2-vector.
  double linear = std::numeric_limits<double>::infinity();
  /// Bound on |d/dt ω_z| (rad/s²).
  double yaw = std::numeric_limits<double>::infinity();
};

/// The command over time from @p start toward @p target (file comment); τ = 0 is the start.
struct CommandRamp {
  VelocityCommand start;             ///< command at τ = 0
  VelocityCommand target;            ///< command the ramp approaches
  CommandAcceleration acceleration;  ///< its bounds

  /// A ramp that is already at @p command (constant over time).
  static CommandRamp constant(const VelocityCommand& command) {
    return CommandRamp{command, command, CommandAcceleration{}};
  }

  /// T_v (s): when the linear part reaches the target (0 if it starts there or a_lin = ∞).
  double linearDuration() const {
    const double d = std::hypot(target.forward - start.forward, target.lateral - start.lateral);
    return d == 0.0 ? 0.0 : d / acceleration.linear;
  }
  /// T_ω (s): when the yaw rate reaches the target (0 if it starts there or a_yaw = ∞).
  double yawDuration() const {
    const double d = std::abs(target.yaw_rate - start.yaw_rate);
    return d == 0.0 ? 0.0 : d / acceleration.yaw;
  }
  /// True if the command is the target from τ = 0 on.
  bool isConstant() const { return linearDuration() == 0.0 && yawDuration() == 0.0; }

  /// The command at @p tau (s): each part moves by at most a·τ from the start and is exactly
  /// the target from its duration on (so from τ = 0 on for a step); before τ = 0, the start.
  VelocityCommand at(double tau) const {
    VelocityCommand c = target;
    const double tv = linearDuration();
    if (tau < tv) {
      const double f = tau > 0.0 ? tau / tv : 0.0;
      c.forward = start.forward + (target.forward - start.forward) * f;
      c.lateral = start.lateral + (target.lateral - start.lateral) * f;
    }
    const double tw = yawDuration();
    if (tau < tw) {
      const double f = tau > 0.0 ? tau / tw : 0.0;
      c.yaw_rate = start.yaw_rate + (target.yaw_rate - start.yaw_rate) * f;
    }
    return c;
  }
};

/// @p current moved toward @p target by at most @p acceleration · @p dt (@p dt ≥ 0, s): one
/// step of the tracked command (CommandRamp{current, target, acceleration}.at(dt)).
inline VelocityCommand rampToward(const VelocityCommand& current, const VelocityCommand& target,
                                  const CommandAcceleration& acceleration, double dt) {
  return CommandRamp{current, target, acceleration}.at(dt);
}

}  // namespace legged_nmpc
