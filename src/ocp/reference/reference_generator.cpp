// Compiled once in the core: ReferenceGenerator is not a template; its evaluations (a few
// sin/cos, or a quadrature under a ramp) are far larger than a call.
#include "legged_nmpc/ocp/reference/reference_generator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace legged_nmpc {

ReferenceGenerator::ReferenceGenerator(double mass, double nominal_base_height,
                                       const Eigen::Matrix<double, kNumJoints, 1>& default_joints,
                                       const CommandLimits& limits)
    : mass_(mass),
      base_height_(nominal_base_height),
      default_joints_(default_joints),
      limits_(limits) {
  if (!(mass_ > 0.0)) throw std::invalid_argument("ReferenceGenerator: mass must be > 0");
}

void ReferenceGenerator::reset(double t0, const StateVector& state, const CommandRamp& ramp,
                               double ground_height) {
  if (!(ramp.acceleration.linear > 0.0 && ramp.acceleration.yaw > 0.0)) {
    throw std::invalid_argument("ReferenceGenerator::reset: ramp accelerations must be > 0");
  }
  t0_ = t0;
  p0_ = state.segment<2>(state_index::kBasePosition);
  yaw0_ = state(state_index::kBaseOrientation);
  ground_height_ = ground_height;
  ramp_ = CommandRamp{clamp(ramp.start), clamp(ramp.target), ramp.acceleration};
  yaw_ramp_duration_ = ramp_.yawDuration();
  yaw_at_ramp_end_ =
      yaw0_ + 0.5 * (ramp_.start.yaw_rate + ramp_.target.yaw_rate) * yaw_ramp_duration_;
  const double t_lin = ramp_.linearDuration();
  breaks_ = {0.0, std::min(t_lin, yaw_ramp_duration_), std::max(t_lin, yaw_ramp_duration_)};
  displacement_at_break_[0].setZero();
  for (int i = 1; i < 3; ++i) {
    displacement_at_break_[i] = displacement_at_break_[i - 1];
    if (breaks_[i] > breaks_[i - 1]) {
      displacement_at_break_[i] += quadrature(breaks_[i - 1], breaks_[i]);
    }
  }
  for (int i = 0; i < 3; ++i) yaw_at_break_[i] = yawAt(breaks_[i]);
}

VelocityCommand ReferenceGenerator::clamp(const VelocityCommand& c, const CommandLimits& limits) {
  VelocityCommand out;
  out.forward = std::clamp(c.forward, -limits.max_forward_velocity, limits.max_forward_velocity);
  out.lateral = std::clamp(c.lateral, -limits.max_lateral_velocity, limits.max_lateral_velocity);
  out.yaw_rate = std::clamp(c.yaw_rate, -limits.max_yaw_rate, limits.max_yaw_rate);
  return out;
}

void ReferenceGenerator::stateReference(double t, StateVector* s_ref) const {
  const double tau = t - t0_;
  // The piece of [0, ∞) that holds τ (file comment): the last one once both ramps are done.
  // Empty pieces pass τ on to the next (a constant command always has its closed form).
  int i = 2;
  while (i > 0 && tau < breaks_[i]) --i;
  while (i < 2 && breaks_[i + 1] == breaks_[i]) ++i;
  const double b = breaks_[i];
  Eigen::Vector2d d;
  if (i == 2) {
    constantCommandDisplacement(yaw_at_break_[2], tau - b, ramp_.target, &d);
    d += displacement_at_break_[2];
  } else {
    d = displacement_at_break_[i] + quadrature(b, tau);
  }
  const VelocityCommand v = ramp_.at(tau);
  const double yaw = yawAt(tau);
  const double c = std::cos(yaw), s = std::sin(yaw);
  s_ref->setZero();
  s_ref->segment<3>(state_index::kComVelocity) << c * v.forward - s * v.lateral,
      s * v.forward + c * v.lateral, 0.0;
  s_ref->segment<3>(state_index::kBasePosition) << p0_.x() + d.x(), p0_.y() + d.y(),
      ground_height_ + base_height_;
  s_ref->segment<3>(state_index::kBaseOrientation) << yaw, 0.0, 0.0;
  s_ref->segment<kNumJoints>(state_index::kJointPositions) = default_joints_;
}

void ReferenceGenerator::inputReference(ContactFlags contacts, InputVector* u_ref) const {
  u_ref->setZero();
  const int n = contacts.numStance();
  if (n == 0) return;
  const Eigen::Vector3d f =
      (Eigen::Vector3d(0.0, 0.0, mass_ * kGravityAcceleration) - external_force_) / n;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (contacts.inContact(leg)) u_ref->segment<3>(input_index::contactForce(leg)) = f;
  }
}

// ψ(τ): ψ0 + ∫₀^τ ω, with ω = the start's before τ = 0.
double ReferenceGenerator::yawAt(double tau) const {
  const double w0 = ramp_.start.yaw_rate;
  if (tau < 0.0) return yaw0_ + w0 * tau;
  if (tau < yaw_ramp_duration_) {
    return yaw0_ + tau * (w0 + 0.5 * (ramp_.target.yaw_rate - w0) * (tau / yaw_ramp_duration_));
  }
  return yaw_at_ramp_end_ + ramp_.target.yaw_rate * (tau - yaw_ramp_duration_);
}

// ∫ R_z(ψb + ω σ) [vx; vy] dσ over [0, h] for the constant @p command (ω its yaw rate).
void ReferenceGenerator::constantCommandDisplacement(double yaw_b, double h,
                                                     const VelocityCommand& command,
                                                     Eigen::Vector2d* d) {
  const double wz = command.yaw_rate;
  const double vx = command.forward;
  const double vy = command.lateral;
  if (std::abs(wz * h) < 1e-6) {
    // Second-order expansion about the midpoint angle (exact to O((ω h)³)).
    const double ym = yaw_b + 0.5 * wz * h;
    const double cm = std::cos(ym), sm = std::sin(ym);
    *d << h * (cm * vx - sm * vy), h * (sm * vx + cm * vy);
  } else {
    const double yaw = yaw_b + wz * h;
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double c0 = std::cos(yaw_b), s0 = std::sin(yaw_b);
    // ∫ cos = (sin ψ − sin ψb)/ω, ∫ sin = (cos ψb − cos ψ)/ω.
    const double ic = (s - s0) / wz;
    const double is = (c0 - c) / wz;
    *d << ic * vx - is * vy, is * vx + ic * vy;
  }
}

// ∫ R_z(ψ(σ)) v_h(σ) dσ over [a, b], by composite 5-point Gauss–Legendre (both ends inside
// one piece, where the integrand is smooth).
Eigen::Vector2d ReferenceGenerator::quadrature(double a, double b) const {
  static constexpr double kNodes[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                       0.5384693101056831, 0.9061798459386640};
  static constexpr double kWeights[5] = {0.2369268850561891, 0.4786286704993665,
                                         0.5688888888888889, 0.4786286704993665,
                                         0.2369268850561891};
  const int panels = std::clamp(static_cast<int>(std::ceil(std::abs(b - a) / kMaxPanel)), 1,
                                kMaxPanels);
  const double h = (b - a) / panels;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int p = 0; p < panels; ++p) {
    const double mid = a + (p + 0.5) * h;
    for (int j = 0; j < 5; ++j) {
      const double sigma = mid + 0.5 * h * kNodes[j];
      const VelocityCommand v = ramp_.at(sigma);
      const double yaw = yawAt(sigma);
      const double c = std::cos(yaw), s = std::sin(yaw);
      sum.x() += kWeights[j] * (c * v.forward - s * v.lateral);
      sum.y() += kWeights[j] * (s * v.forward + c * v.lateral);
    }
  }
  return 0.5 * h * sum;
}

}  // namespace legged_nmpc
