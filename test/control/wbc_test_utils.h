#pragma once
/// @file wbc_test_utils.h
/// Shared by the test/control/ suites: the ANYmal C model and WBC settings from the repository,
/// and hand-made policies (constant plans, plans from a function of time).

#include <functional>
#include <string>

#include "legged_nmpc/control/wbc_settings.h"
#include "legged_nmpc/control/whole_body_controller.h"
#include "legged_nmpc/model/model.h"
#include "legged_nmpc/mpc/policy.h"

namespace legged_nmpc::testing {

inline std::string repoPath(const std::string& relative) {
  return std::string(LEGGED_NMPC_SOURCE_DIR) + "/" + relative;
}

inline const LegFrames& anymalLegFrames() {
  static const LegFrames legs = loadLegFrames(repoPath("config/anymal_c/robot.yaml"));
  return legs;
}

inline const RobotModel& anymalRobotModel() {
  static const RobotModel model = loadRobotModel(anymalLegFrames());
  return model;
}

/// The shipped settings (config/anymal_c/wbc.yaml).
inline WbcSettings shippedWbcSettings() {
  return loadWbcSettings(repoPath("config/anymal_c/wbc.yaml"));
}

/// A policy of @p horizon equal intervals on [t0, t1] whose state, input and contacts at each
/// node/interval come from @p plan(t, &s, &u, &contacts) (inputs and contacts sampled at the
/// interval start, as the OCP holds them); gains zero.
inline Policy policyFromFunction(
    double t0, double t1, int horizon,
    const std::function<void(double, StateVector*, InputVector*, ContactFlags*)>& plan) {
  Policy p(horizon);
  for (int k = 0; k <= horizon; ++k) {
    const double t = t0 + (t1 - t0) * k / horizon;
    p.times[k] = t;
    InputVector u;
    ContactFlags c;
    plan(t, &p.states[k], &u, &c);
    if (k < horizon) {
      p.inputs[k] = u;
      p.contacts[k] = c;
    }
  }
  p.valid = true;
  return p;
}

/// A constant plan: state @p s, input @p u, contacts @p contacts on [t0, t1] (zero gains).
inline Policy constantPolicy(const StateVector& s, const InputVector& u, ContactFlags contacts,
                             double t0, double t1, int horizon = 10) {
  return policyFromFunction(t0, t1, horizon,
                            [&](double, StateVector* x, InputVector* in, ContactFlags* c) {
                              *x = s;
                              *in = u;
                              *c = contacts;
                            });
}

/// Standing state at base position @p p_WB (level, zero yaw) with joints @p q_j: zero momentum.
inline StateVector standingState(const Eigen::Vector3d& p_WB, const Eigen::VectorXd& q_j) {
  StateVector s = StateVector::Zero();
  s.segment<3>(state_index::kBasePosition) = p_WB;
  s.segment<kNumJoints>(state_index::kJointPositions) = q_j;
  return s;
}

/// Input with m·g / n_stance upward on every stance foot and zero joint velocities.
inline InputVector standingInput(double mass, ContactFlags contacts) {
  InputVector u = InputVector::Zero();
  const int n = contacts.numStance();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (contacts.inContact(leg)) u(input_index::contactForce(leg) + 2) = mass * kGravity / n;
  }
  return u;
}

}  // namespace legged_nmpc::testing
