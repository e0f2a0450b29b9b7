// Compiled once in the core: Mpc is not a template and runs once per MPC update; inlining its
// set-up and update into every caller only recompiled the OCP and the SQP solver there.
#include "legged_nmpc/mpc/mpc.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/mpc/warm_start.h"
#include "legged_nmpc/ocp/locomotion_problem.h"
#include "legged_nmpc/ocp/reference/reference_generator.h"
#include "legged_nmpc/solver/sqp_settings.h"
#include "legged_nmpc/solver/sqp_solver.h"

namespace legged_nmpc {
namespace {

// The MPC's SQP, with buffers for the larger of the two iteration counts it solves with (every
// update passes its own count to solve()).
SqpSettings solverSettings(const MpcSettings& settings) {
  SqpSettings s = settings.sqp;
  s.max_iterations = std::max(settings.sqp.max_iterations, settings.initial_sqp_iterations);
  return s;
}

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

Mpc::Mpc(const RobotModel& model, const LegFrames& legs, const TaskSettings& task,
         const GaitLibrary& gaits, const MpcSettings& settings, double start_time)
    : settings_((settings.validate(), settings)),
      task_(task),
      problem_(std::make_unique<LocomotionProblem>(model, legs, task_)),
      solver_(std::make_unique<SqpSolver>(*problem_, solverSettings(settings))),
      gaits_(gaits, settings.initial_gait, start_time, settings.gait_switch_lead_time),
      policy_(problem_->horizon()) {
  const int n = problem_->horizon();
  modes_.reserve(64);
  times_.assign(static_cast<std::size_t>(n) + 1, 0.0);
  contacts_.assign(static_cast<std::size_t>(n), ContactFlags::stance());
  x_guess_.assign(static_cast<std::size_t>(n) + 1, Eigen::VectorXd::Zero(kStateDim));
  u_guess_.assign(static_cast<std::size_t>(n), Eigen::VectorXd::Zero(kInputDim));
  x0_ = Eigen::VectorXd::Zero(kStateDim);
  last_error_.reserve(256);
}

Mpc::~Mpc() = default;

MpcStatus Mpc::setCommand(const VelocityCommand& command) {
  if (!std::isfinite(command.forward) || !std::isfinite(command.lateral) ||
      !std::isfinite(command.yaw_rate)) {
    last_error_ = "setCommand: non-finite command component; the previous command is kept";
    return MpcStatus::kInvalidCommand;
  }
  command_ = ReferenceGenerator::clamp(command, task_.commands);
  const bool clamped = command_.forward != command.forward ||
                       command_.lateral != command.lateral ||
                       command_.yaw_rate != command.yaw_rate;
  return clamped ? MpcStatus::kCommandClamped : MpcStatus::kOk;
}

MpcStatus Mpc::requestGait(const std::string& name, double t, double* switch_time) {
  if (!gaits_.library().contains(name)) {
    last_error_ = "unknown gait '" + name + "'; known gaits:";
    for (const std::string& known : gaits_.library().names()) last_error_ += " " + known;
    return MpcStatus::kUnknownGait;
  }
  if (!std::isfinite(t)) {
    last_error_ = "requestGait: time is not finite";
    return MpcStatus::kInvalidRequest;
  }
  try {
    const double ts = gaits_.requestGait(name, t);
    if (switch_time != nullptr) *switch_time = ts;
  } catch (const std::exception& e) {
    last_error_ = e.what();
    return MpcStatus::kInvalidRequest;
  }
  return MpcStatus::kOk;
}

const Policy& Mpc::update(double t, const StateVector& s_measured) {
  const auto start = std::chrono::steady_clock::now();
  info_.time = t;
  ++info_.updates;
  info_.solve_ms = 0.0;
  info_.sqp_iterations = 0;
  if (!std::isfinite(t) || !s_measured.allFinite()) {
    info_.status = MpcStatus::kNonFiniteState;
    info_.update_ms = msSince(start);
    return policy_;
  }
  // The time since the previous update (0 at the first; a clock that went back holds).
  const double dt = has_update_time_ ? std::max(0.0, t - last_update_time_) : 0.0;
  last_update_time_ = t;
  has_update_time_ = true;
  tracked_command_ = rampToward(tracked_command_, command_, settings_.command_acceleration, dt);
  estimateExternalForce(t, s_measured);
  try {
    gaits_.modeSchedule(t, t + task_.horizon, &modes_);
    problem_->setup(t, s_measured, modes_,
                    CommandRamp{tracked_command_, command_, settings_.command_acceleration});
    const int n = problem_->horizon();
    for (int k = 0; k <= n; ++k) times_[static_cast<std::size_t>(k)] = problem_->nodeTime(k);
    for (int k = 0; k < n; ++k) contacts_[static_cast<std::size_t>(k)] = problem_->contactFlags(k);
    int iterations = settings_.sqp.max_iterations;
    // A plan that ended before t (updates failed for a whole horizon) says nothing about the
    // new one: shifting it would extrapolate its last state over the whole horizon.
    if (policy_.valid && t < policy_.endTime()) {
      shiftGuess(policy_, times_, contacts_, problem_->mass(),
                 ReferenceGenerator::kGravityAcceleration, &x_guess_, &u_guess_);
    } else {
      problem_->standingGaitGuess(s_measured, &x_guess_, &u_guess_);
      iterations = settings_.initial_sqp_iterations;
    }
    x0_ = s_measured;
    const SqpResult& result = solver_->solve(x0_, x_guess_, u_guess_, iterations);
    info_.sqp_status = result.status;
    info_.sqp_iterations = result.iterations;
    info_.solve_ms = result.total_ms;
    info_.cost = result.cost;
    info_.constraint_violation = result.constraint_violation;
    if (isUsable(result.status)) {
      fillPolicy(result);
      info_.status = MpcStatus::kOk;
    } else {
      info_.status = MpcStatus::kSolverFailed;
      ++info_.failures;
    }
  } catch (const std::exception&) {
    // Not expected (setup throws only for a non-finite t and accelerations that are not
    // > 0, both checked before); never propagate.
    info_.status = MpcStatus::kInternalError;
    ++info_.failures;
  }
  info_.update_ms = msSince(start);
  return policy_;
}

void Mpc::estimateExternalForce(double t, const StateVector& s_measured) {
  const ExternalForceEstimate& est = settings_.external_force_estimate;
  const double gain = est.gain, max_xy = est.max_horizontal, max_z = est.max_vertical;
  if (gain > 0.0 && policy_.valid) {
    const double age = t - policy_.startTime();
    if (age > 1e-6 && t <= policy_.endTime()) {
      policy_.evaluate(t, &sample_);
      const Eigen::Vector3d e = s_measured.segment<3>(state_index::kComVelocity) -
                                sample_.x.segment<3>(state_index::kComVelocity);
      const Eigen::Vector3d bound(max_xy, max_xy, max_z);
      external_force_ += gain * problem_->mass() / age * e;
      external_force_ = external_force_.cwiseMin(bound).cwiseMax(-bound);
    }
  }
  problem_->setExternalForce(external_force_);
}

void Mpc::fillPolicy(const SqpResult& result) {
  const int n = problem_->horizon();
  for (int k = 0; k <= n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    policy_.times[i] = times_[i];
    policy_.states[i] = result.x[i];
  }
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    policy_.inputs[i] = result.u[i];
    if (settings_.sqp.use_feedback_policy) policy_.gains[i] = result.K[i];  // else zero, as built
    policy_.contacts[i] = contacts_[i];
  }
  policy_.valid = true;
}

}  // namespace legged_nmpc
