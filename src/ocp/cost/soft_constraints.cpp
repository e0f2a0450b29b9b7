// Compiled once in the core: the non-template penalties (values, gradients, the friction
// margin) are loops over the 12 joints and 4 feet; the templates that write into the caller's
// matrices stay in the header.
#include "legged_nmpc/ocp/cost/soft_constraints.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace legged_nmpc {

SoftConstraints::SoftConstraints(const JointLimits& limits, bool use_position_limits,
                                 bool use_velocity_limits, const FrictionConeSettings& cone,
                                 const RelaxedBarrierSettings& barrier,
                                 BarrierCurvature cone_curvature, bool recenter)
    : limits_(limits),
      use_position_(use_position_limits),
      use_velocity_(use_velocity_limits),
      cone_(cone, barrier),
      barrier_(barrier),
      cone_curvature_(cone_curvature),
      recenter_(recenter) {}

double SoftConstraints::stateValue(const StateVector& s) const {
  if (!use_position_) return 0.0;
  double value = 0.0;
  for (int j = 0; j < kNumJoints; ++j) {
    const double q = s(state_index::kJointPositions + j);
    if (std::isfinite(limits_.position_lower(j))) {
      value += barrier_.value(q - limits_.position_lower(j));
    }
    if (std::isfinite(limits_.position_upper(j))) {
      value += barrier_.value(limits_.position_upper(j) - q);
    }
  }
  return value;
}

double SoftConstraints::inputValue(const InputVector& u, ContactFlags contacts) const {
  double value = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (contacts.inContact(leg)) {
      value += cone_.barrierValue(u.segment<3>(input_index::contactForce(leg)));
    }
  }
  if (use_velocity_) {
    for (int j = 0; j < kNumJoints; ++j) {
      const double v = u(input_index::kJointVelocities + j);
      const double lim = limits_.velocity(j);
      if (std::isfinite(lim)) value += barrier_.value(v + lim) + barrier_.value(lim - v);
    }
  }
  return value;
}

void SoftConstraints::stateGradient(const StateVector& s, StateVector* g) const {
  g->setZero();
  if (!use_position_) return;
  for (int j = 0; j < kNumJoints; ++j) {
    const int i = state_index::kJointPositions + j;
    if (std::isfinite(limits_.position_lower(j))) {
      (*g)(i) += barrier_.derivative(s(i) - limits_.position_lower(j));
    }
    if (std::isfinite(limits_.position_upper(j))) {
      (*g)(i) -= barrier_.derivative(limits_.position_upper(j) - s(i));
    }
  }
}

void SoftConstraints::inputGradient(const InputVector& u, ContactFlags contacts,
                                    InputVector* g) const {
  g->setZero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!contacts.inContact(leg)) continue;
    const int o = input_index::contactForce(leg);
    g->segment<3>(o) = cone_.barrierModel(u.segment<3>(o)).gradient;
  }
  if (use_velocity_) {
    for (int j = 0; j < kNumJoints; ++j) {
      const int i = input_index::kJointVelocities + j;
      const double lim = limits_.velocity(j);
      if (!std::isfinite(lim)) continue;
      (*g)(i) = barrier_.derivative(u(i) + lim) - barrier_.derivative(lim - u(i));
    }
  }
}

double SoftConstraints::stateValue(const StateVector& s, const StateVector& s_ref) const {
  if (!recenter_) return stateValue(s);
  StateVector g_ref;
  stateGradient(s_ref, &g_ref);
  return stateValue(s) - stateValue(s_ref) - g_ref.dot(s - s_ref);
}

double SoftConstraints::inputValue(const InputVector& u, const InputVector& u_ref,
                                   ContactFlags contacts) const {
  if (!recenter_) return inputValue(u, contacts);
  InputVector g_ref;
  inputGradient(u_ref, contacts, &g_ref);
  return inputValue(u, contacts) - inputValue(u_ref, contacts) - g_ref.dot(u - u_ref);
}

double SoftConstraints::frictionMargin(const InputVector& u, ContactFlags contacts) const {
  double margin = std::numeric_limits<double>::infinity();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (contacts.inContact(leg)) {
      margin = std::min(margin, cone_.value(u.segment<3>(input_index::contactForce(leg))));
    }
  }
  return margin;
}

}  // namespace legged_nmpc
