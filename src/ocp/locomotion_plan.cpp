// Compiled once in the core: summarizing, shifting and writing plans allocates and runs off the
// real-time path; nothing gains from inlining it into the tools and tests.
#include "legged_nmpc/ocp/locomotion_plan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <vector>

namespace legged_nmpc {

PlanSummary summarizePlan(const LocomotionProblem& problem, const SqpResult& plan) {
  PlanSummary s;
  CentroidalDynamics dyn(problem.dynamicsParameters(), problem.centroidalModelKind());
  const int n = problem.horizon();
  std::array<int, kNumLegs> stance_count{};
  for (auto& f : s.mean_stance_force) f.setZero();
  for (int k = 0; k < n; ++k) {
    const StateVector x = plan.x[k];
    const InputVector u = plan.u[k];
    const ContactFlags c = problem.contactFlags(k);
    s.max_joint_velocity =
        std::max(s.max_joint_velocity, u.segment<kNumJoints>(input_index::kJointVelocities)
                                           .cwiseAbs().maxCoeff());
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Eigen::Vector3d f = u.segment<3>(input_index::contactForce(leg));
      if (c.inContact(leg)) {
        s.mean_stance_force[leg] += f;
        ++stance_count[leg];
        s.min_normal_force = std::min(s.min_normal_force, f.z());
        s.max_normal_force = std::max(s.max_normal_force, f.z());
        s.max_tangential_force = std::max(s.max_tangential_force, f.head<2>().norm());
        s.max_stance_foot_speed = std::max(s.max_stance_foot_speed, dyn.footVelocity(x, u, leg).norm());
        s.min_friction_margin =
            std::min(s.min_friction_margin, problem.softConstraints().frictionCone().value(f));
      } else {
        s.max_swing_force = std::max(s.max_swing_force, f.cwiseAbs().maxCoeff());
      }
    }
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (stance_count[leg] > 0) s.mean_stance_force[leg] /= stance_count[leg];
  }
  const StateVector xN = plan.x[n];
  s.final_com_velocity = xN.segment<3>(state_index::kComVelocity);
  s.final_base_position = xN.segment<3>(state_index::kBasePosition);
  const double t_begin = problem.nodeTime(0);
  const double t_end = problem.nodeTime(n);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (const SwingPhase& swing : problem.swingPlanner().swings(leg)) {
      if (swing.liftoff_time < t_begin || swing.touchdown_time > t_end) continue;
      double z_max = -std::numeric_limits<double>::infinity();
      for (int k = 0; k <= n; ++k) {
        const double t = problem.nodeTime(k);
        if (t < swing.liftoff_time || t > swing.touchdown_time) continue;
        z_max = std::max(z_max, dyn.footPosition(plan.x[k], leg).z());
      }
      ++s.num_apexes;
      s.max_apex_error = std::max(s.max_apex_error, std::abs(z_max - swing.apex_height));
    }
  }
  return s;
}

int intervalIndex(const std::vector<double>& times, double t) {
  const int n = static_cast<int>(times.size()) - 1;
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const int k = static_cast<int>(it - times.begin()) - 1;
  return std::clamp(k, 0, n - 1);
}

void shiftGuess(const LocomotionProblem& problem, const SqpResult& previous,
                std::vector<Eigen::VectorXd>* x, std::vector<Eigen::VectorXd>* u) {
  const int n = problem.horizon();
  const std::vector<double>& old_t = previous.time;
  const double old_end = old_t.back();
  x->resize(static_cast<std::size_t>(n + 1));
  u->resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double tm = problem.timeGrid().midpoint(k);
    if (tm < old_end) {
      (*u)[k] = previous.u[intervalIndex(old_t, tm)];
      continue;
    }
    (*u)[k] = problem.inputReference(k);
    for (int j = k - 1; j >= 0; --j) {
      if (problem.timeGrid().midpoint(j) < old_end &&
          problem.contactFlags(j) == problem.contactFlags(k)) {
        (*u)[k] = previous.u[intervalIndex(old_t, problem.timeGrid().midpoint(j))];
        break;
      }
    }
  }
  CentroidalDynamics dyn(problem.dynamicsParameters(), problem.centroidalModelKind());
  CentroidalRk4Adapter adapter{&dyn};
  CentroidalRk4 rk4;
  for (int k = 0; k <= n; ++k) {
    const double t = problem.nodeTime(k);
    if (k == 0) {
      (*x)[0] = problem.initialState();
    } else if (t <= old_end) {
      const int i = intervalIndex(old_t, t);
      const double w = std::clamp((t - old_t[i]) / (old_t[i + 1] - old_t[i]), 0.0, 1.0);
      (*x)[k] = (1.0 - w) * previous.x[i] + w * previous.x[i + 1];
    } else {
      StateVector next;
      rk4.step(adapter, StateVector((*x)[k - 1]), InputVector((*u)[k - 1]),
               problem.intervalDuration(k - 1), &next);
      (*x)[k] = next;
    }
  }
}

void writePlanCsv(const LocomotionProblem& problem, const SqpResult& plan, std::ostream& out) {
  out << "t";
  for (int i = 0; i < kStateDim; ++i) out << ",s" << i;
  for (int i = 0; i < kInputDim; ++i) out << ",u" << i;
  for (int leg = 0; leg < kNumLegs; ++leg) out << ",c_" << kLegNames[leg];
  out << "\n";
  const int n = problem.horizon();
  out.precision(10);
  for (int k = 0; k <= n; ++k) {
    const int ku = std::min(k, n - 1);
    out << problem.nodeTime(k);
    for (int i = 0; i < kStateDim; ++i) out << "," << plan.x[k](i);
    for (int i = 0; i < kInputDim; ++i) out << "," << plan.u[ku](i);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      out << "," << (problem.contactFlags(ku).inContact(leg) ? 1 : 0);
    }
    out << "\n";
  }
}

}  // namespace legged_nmpc
