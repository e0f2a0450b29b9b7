#pragma once
/// @file reference_generator.h
/// State and input references of the tracking cost (paper §2.2, s^REF(t), u^REF(t)) from a
/// velocity command and the current state.
///
/// Command: v_x, v_y in the heading frame (yaw only) and the yaw rate ω_z, clamped to the
/// CommandLimits; over the horizon it follows a CommandRamp (command_ramp.h) from the command
/// tracked now to the requested one, v_h(τ) = (v_x, v_y)(τ), ω(τ) (a constant command is the
/// ramp that starts at its target). With ψ0 the current yaw and (x0, y0) the current base
/// position, over the horizon t ∈ [t0, t0 + T], τ = t − t0:
///   ψ(τ)     = ψ0 + ∫₀^τ ω                     (the state's yaw: the reference starts at the
///                                              current branch, so it is unwrapped near it;
///                                              quadratic in τ while ω ramps, then linear)
///   v_W(τ)   = R_z(ψ(τ)) [v_h(τ), 0]           (commanded velocity in the world frame)
///   p_xy(τ)  = p0_xy + ∫₀^τ v_W                (see below)
///   z        = ground height + nominal base height,  pitch = roll = 0,
///   v_com    = v_W(τ),   L_com/m = 0,   q_j = default posture.
/// Input reference: m·g / n_stance on the z component of every stance foot (0 for FLY), 0 on
/// swing feet, 0 joint velocities.
///
/// p_xy: the ramp ends of the linear part (T_v) and of the yaw rate (T_ω) cut [0, ∞) into at
/// most three pieces on which v_h and ψ are polynomials. On the last one (both ramps done, a
/// constant command) the integral has a closed form (exact; for a constant command it is the
/// whole horizon, as it always was). Under a yaw ramp ψ is quadratic and ∫ R_z(ψ) has no
/// elementary form (Fresnel integrals), so the pieces before it use Gauss–Legendre quadrature,
/// 5 points per panel of at most 0.25 s: on a polynomial v_h and a ψ whose rate stays within the
/// command limits its error is far below 1e-12 m (tested against a fine midpoint rule to the
/// rule's own 1e-9 m).
/// The positions at the piece ends are integrated once in reset(); a node inside a ramp costs
/// at most ceil(1 s / 0.25 s) · 5 = 20 sin/cos pairs, a node after it a few (measured: reset +
/// 68 nodes 1.9 µs for a constant command, 15.5 µs with both ramps across the whole horizon).
///
/// Why v_com = the commanded base velocity: in steady walking the CoM moves with the base.
/// Everything is allocation-free and cheap.

#include <Eigen/Core>
#include <array>

#include "legged_nmpc/ocp/reference/command_ramp.h"
#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"
#include "legged_nmpc/ocp/task_settings.h"

namespace legged_nmpc {

/// Builds s^REF(t) and u^REF(t) (see the file comment).
class ReferenceGenerator {
 public:
  /// @p mass total mass (kg), @p nominal_base_height base origin above the ground (m),
  /// @p default_joints standing posture (12), @p limits command limits.
  ReferenceGenerator(double mass, double nominal_base_height,
                     const Eigen::Matrix<double, kNumJoints, 1>& default_joints,
                     const CommandLimits& limits);

  /// Starts a horizon at @p t0 from the current @p state (its p_WB x, y and yaw are used) with
  /// the constant @p command (clamped to the limits), on flat ground at @p ground_height (m).
  void reset(double t0, const StateVector& state, const VelocityCommand& command,
             double ground_height = 0.0) {
    reset(t0, state, CommandRamp::constant(command), ground_height);
  }
  /// Starts a horizon at @p t0 from the current @p state with the command following @p ramp
  /// from t0 on (its start and target clamped to the limits), on flat ground at
  /// @p ground_height (m). Throws std::invalid_argument if an acceleration of the ramp is not
  /// > 0 (NaN, 0 or negative; +∞ is a step).
  void reset(double t0, const StateVector& state, const CommandRamp& ramp,
             double ground_height = 0.0);

  /// The command after clamping to the limits.
  static VelocityCommand clamp(const VelocityCommand& c, const CommandLimits& limits);
  VelocityCommand clamp(const VelocityCommand& c) const { return clamp(c, limits_); }

  /// s^REF(@p t) (24). Meant for t ≥ t0 (before t0 the start command extends backwards).
  void stateReference(double t, StateVector* s_ref) const;
  /// s^REF(@p t) (24), returned.
  StateVector stateReference(double t) const {
    StateVector s;
    stateReference(t, &s);
    return s;
  }

  /// u^REF for the contact flags @p contacts (24): (m·g e_z − f_ext) / n_stance on every stance
  /// foot (m·g / n_stance on z without an external force), else 0.
  void inputReference(ContactFlags contacts, InputVector* u_ref) const;

  /// The external force (world, N) the stance feet do not have to carry (see inputReference).
  void setExternalForce(const Eigen::Vector3d& f_ext) { external_force_ = f_ext; }
  /// u^REF, returned.
  InputVector inputReference(ContactFlags contacts) const {
    InputVector u;
    inputReference(contacts, &u);
    return u;
  }

  /// |g| used for the force reference (m/s², the dynamics' 9.81).
  static constexpr double kGravityAcceleration = 9.81;

  /// The clamped command the current horizon ramps to (for a constant command: the command).
  const VelocityCommand& command() const { return ramp_.target; }
  /// The clamped command ramp of the current horizon (τ = 0 at startTime()).
  const CommandRamp& ramp() const { return ramp_; }
  /// The commanded heading-frame velocity and yaw rate at @p t (s).
  VelocityCommand commandAt(double t) const { return ramp_.at(t - t0_); }
  /// Start time of the current horizon (s).
  double startTime() const { return t0_; }
  /// Total mass (kg).
  double mass() const { return mass_; }
  /// Nominal base height above the ground (m).
  double nominalBaseHeight() const { return base_height_; }
  /// Default joint posture (12).
  const Eigen::Matrix<double, kNumJoints, 1>& defaultJoints() const { return default_joints_; }

 private:
  // Gauss–Legendre panels (file comment): 5 nodes per panel of at most kMaxPanel seconds, at
  // most kMaxPanels panels per integral (a ramp longer than 16 s, from an acceleration far
  // below any useful one, gets longer panels rather than an unbounded cost).
  static constexpr double kMaxPanel = 0.25;
  static constexpr int kMaxPanels = 64;

  double yawAt(double tau) const;

  static void constantCommandDisplacement(double yaw_b, double h, const VelocityCommand& command,
                                          Eigen::Vector2d* d);

  Eigen::Vector2d quadrature(double a, double b) const;

  double mass_;
  Eigen::Vector3d external_force_ = Eigen::Vector3d::Zero();  // setExternalForce()
  double base_height_;
  Eigen::Matrix<double, kNumJoints, 1> default_joints_;
  CommandLimits limits_;
  double t0_ = 0.0;
  Eigen::Vector2d p0_ = Eigen::Vector2d::Zero();
  double yaw0_ = 0.0;
  double ground_height_ = 0.0;
  CommandRamp ramp_ = CommandRamp::constant(VelocityCommand{});
  double yaw_ramp_duration_ = 0.0;  // T_ω (s)
  double yaw_at_ramp_end_ = 0.0;    // ψ(T_ω)
  // Ends of the pieces of [0, ∞) (0, min(T_v, T_ω), max(T_v, T_ω)), the displacement ∫ v_W and
  // the yaw at each.
  std::array<double, 3> breaks_{};
  std::array<Eigen::Vector2d, 3> displacement_at_break_{
      {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()}};
  std::array<double, 3> yaw_at_break_{};
};

}  // namespace legged_nmpc
