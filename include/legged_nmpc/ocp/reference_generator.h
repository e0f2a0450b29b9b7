#pragma once
/// @file reference_generator.h
/// State and input references of the tracking cost (paper §2.2, s^REF(t), u^REF(t)) from a
/// velocity command and the current state.
///
/// Command: v_x, v_y in the heading frame (yaw only) and the yaw rate ω_z, clamped to the
/// CommandLimits. With ψ0 the current yaw and (x0, y0) the current base position, over the
/// horizon t ∈ [t0, t0 + T], τ = t − t0:
///   ψ(τ)     = ψ0 + ω_z τ                      (the state's yaw: the reference starts at the
///                                              current branch, so it is unwrapped near it)
///   v_W(τ)   = R_z(ψ(τ)) [v_x, v_y, 0]         (commanded velocity in the world frame)
///   p_xy(τ)  = p0_xy + ∫₀^τ v_W                (closed form for ω_z ≠ 0, exact for constant
///                                              commands; no integration error)
///   z        = ground height + nominal base height,  pitch = roll = 0,
///   v_com    = v_W(τ),   L_com/m = 0,   q_j = default posture.
/// Input reference: m·g / n_stance on the z component of every stance foot (0 for FLY), 0 on
/// swing feet, 0 joint velocities.
///
/// Why v_com = the commanded base velocity: in steady walking the CoM moves with the base.
/// Everything is allocation-free and cheap (a few sin/cos per node).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "legged_nmpc/ocp/contact_flags.h"
#include "legged_nmpc/ocp/state_input_layout.h"
#include "legged_nmpc/ocp/task_settings.h"

namespace legged_nmpc {

/// A velocity command in the heading frame.
struct VelocityCommand {
  double forward = 0.0;   ///< v_x (m/s)
  double lateral = 0.0;   ///< v_y (m/s)
  double yaw_rate = 0.0;  ///< ω_z (rad/s)
};

/// Builds s^REF(t) and u^REF(t) (see the file comment).
class ReferenceGenerator {
 public:
  /// @p mass total mass (kg), @p nominal_base_height base origin above the ground (m),
  /// @p default_joints standing posture (12), @p limits command limits.
  ReferenceGenerator(double mass, double nominal_base_height,
                     const Eigen::Matrix<double, kNumJoints, 1>& default_joints,
                     const CommandLimits& limits)
      : mass_(mass),
        base_height_(nominal_base_height),
        default_joints_(default_joints),
        limits_(limits) {
    if (!(mass_ > 0.0)) throw std::invalid_argument("ReferenceGenerator: mass must be > 0");
  }

  /// Starts a horizon at @p t0 from the current @p state (its p_WB x, y and yaw are used) with
  /// @p command (clamped to the limits), on flat ground at @p ground_height (m).
  void reset(double t0, const StateVector& state, const VelocityCommand& command,
             double ground_height = 0.0) {
    t0_ = t0;
    p0_ = state.segment<2>(state_index::kBasePosition);
    yaw0_ = state(state_index::kBaseOrientation);
    ground_height_ = ground_height;
    command_ = clamp(command);
  }

  /// The command after clamping to the limits.
  static VelocityCommand clamp(const VelocityCommand& c, const CommandLimits& limits) {
    VelocityCommand out;
    out.forward = std::clamp(c.forward, -limits.max_forward_velocity, limits.max_forward_velocity);
    out.lateral = std::clamp(c.lateral, -limits.max_lateral_velocity, limits.max_lateral_velocity);
    out.yaw_rate = std::clamp(c.yaw_rate, -limits.max_yaw_rate, limits.max_yaw_rate);
    return out;
  }
  VelocityCommand clamp(const VelocityCommand& c) const { return clamp(c, limits_); }

  /// s^REF(@p t) (24).
  void stateReference(double t, StateVector* s_ref) const {
    const double tau = t - t0_;
    const double wz = command_.yaw_rate;
    const double yaw = yaw0_ + wz * tau;
    const double vx = command_.forward;
    const double vy = command_.lateral;
    const double c = std::cos(yaw), s = std::sin(yaw);
    // ∫ R_z(ψ0 + ω τ') [vx; vy] dτ' over [0, τ].
    double dx, dy;
    if (std::abs(wz * tau) < 1e-6) {
      // Second-order expansion about the midpoint angle (exact to O((ω τ)³)).
      const double ym = yaw0_ + 0.5 * wz * tau;
      const double cm = std::cos(ym), sm = std::sin(ym);
      dx = tau * (cm * vx - sm * vy);
      dy = tau * (sm * vx + cm * vy);
    } else {
      const double c0 = std::cos(yaw0_), s0 = std::sin(yaw0_);
      // ∫ cos = (sin ψ − sin ψ0)/ω, ∫ sin = (cos ψ0 − cos ψ)/ω.
      const double ic = (s - s0) / wz;
      const double is = (c0 - c) / wz;
      dx = ic * vx - is * vy;
      dy = is * vx + ic * vy;
    }
    s_ref->setZero();
    s_ref->segment<3>(state_index::kComVelocity) << c * vx - s * vy, s * vx + c * vy, 0.0;
    s_ref->segment<3>(state_index::kBasePosition) << p0_.x() + dx, p0_.y() + dy,
        ground_height_ + base_height_;
    s_ref->segment<3>(state_index::kBaseOrientation) << yaw, 0.0, 0.0;
    s_ref->segment<kNumJoints>(state_index::kJointPositions) = default_joints_;
  }
  /// s^REF(@p t) (24), returned.
  StateVector stateReference(double t) const {
    StateVector s;
    stateReference(t, &s);
    return s;
  }

  /// u^REF for the contact flags @p contacts (24): m·g / n_stance on stance z, else 0.
  void inputReference(ContactFlags contacts, InputVector* u_ref) const {
    u_ref->setZero();
    const int n = contacts.numStance();
    if (n == 0) return;
    const double fz = mass_ * kGravityAcceleration / n;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (contacts.inContact(leg)) (*u_ref)(input_index::contactForce(leg) + 2) = fz;
    }
  }
  /// u^REF, returned.
  InputVector inputReference(ContactFlags contacts) const {
    InputVector u;
    inputReference(contacts, &u);
    return u;
  }

  /// |g| used for the force reference (m/s², the dynamics' 9.81).
  static constexpr double kGravityAcceleration = 9.81;

  /// The clamped command of the current horizon.
  const VelocityCommand& command() const { return command_; }
  /// Start time of the current horizon (s).
  double startTime() const { return t0_; }
  /// Total mass (kg).
  double mass() const { return mass_; }
  /// Nominal base height above the ground (m).
  double nominalBaseHeight() const { return base_height_; }
  /// Default joint posture (12).
  const Eigen::Matrix<double, kNumJoints, 1>& defaultJoints() const { return default_joints_; }

 private:
  double mass_;
  double base_height_;
  Eigen::Matrix<double, kNumJoints, 1> default_joints_;
  CommandLimits limits_;
  double t0_ = 0.0;
  Eigen::Vector2d p0_ = Eigen::Vector2d::Zero();
  double yaw0_ = 0.0;
  double ground_height_ = 0.0;
  VelocityCommand command_;
};

}  // namespace legged_nmpc
