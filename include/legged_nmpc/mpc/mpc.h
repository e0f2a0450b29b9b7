#pragma once
/// @file mpc.h
/// The receding-horizon loop (docs/architecture.md, paper §4): owns the locomotion OCP, the SQP
/// solver and the gait clock, turns (t, measured state, command, gait requests) into a Policy.
///
/// One update(t, ŝ):
///   1. the mode schedule of [t, t + T] is cut from the gait clock (gait_schedule.h; a gait
///      requested at t_r switches at the first cycle boundary of the running gait at or after
///      t_r + settings.gait_switch_lead_time, so the plan sees every switch coming);
///   1b. the external force at the CoM is estimated from how far the measured CoM velocity is
///      from the previous plan's (integral action; settings.external_force_estimate) and put
///      into the OCP's dynamics and input reference;
///   2. the tracked command moves toward the requested one by at most
///      settings.command_acceleration · (t − t_previous update) (command_ramp.h; it starts at
///      zero, the robot at rest), and the OCP is set up at t from ŝ and the ramp from the
///      tracked to the requested command over the horizon (time grid with a node on every
///      switch, references, swing references; locomotion_problem.h);
///   3. warm start: the previous policy shifted onto the new grid (warm_start.h); the first
///      update (no previous policy) starts from the standing guess with the input reference of
///      each interval's contacts and runs settings.initial_sqp_iterations iterations instead;
///   4. settings.sqp.max_iterations SQP iterations (1 = real-time iteration) from x_0 = ŝ;
///   5. the policy is filled: node times, states, inputs, feedback gains, contact flags per
///      interval.
/// Nothing throws inside update() and, after the first call, nothing allocates: a non-finite
/// input or an unusable SQP result (line search / QP / numerical failure) is reported in
/// info().status and the previous policy is kept as it was (its valid flag says whether there
/// ever was one; the WBC judges its age).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "legged_nmpc/mpc/mpc_settings.h"
#include "legged_nmpc/mpc/policy.h"
#include "legged_nmpc/ocp/reference/command_ramp.h"
#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/gait/gait.h"
#include "legged_nmpc/ocp/gait/gait_schedule.h"
#include "legged_nmpc/ocp/gait/mode_schedule.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"
#include "legged_nmpc/ocp/task_settings.h"
#include "legged_nmpc/solver/sqp_result.h"

namespace legged_nmpc {

// Held by reference or behind a pointer only (src/mpc/mpc.cpp includes them): users of
// problem() include legged_nmpc/ocp/locomotion_problem.h themselves.
struct LegFrames;
class LocomotionProblem;
class RobotModel;
class SqpSolver;

/// Outcome of an Mpc call.
enum class MpcStatus {
  kOk,               ///< done as asked
  kCommandClamped,   ///< setCommand: accepted after clamping to the task's command limits
  kInvalidCommand,   ///< setCommand: a non-finite component; the previous command is kept
  kUnknownGait,      ///< requestGait: no gait of that name (lastError() lists the known ones)
  kInvalidRequest,   ///< requestGait: the time is not finite or before the gait clock start
  kNonFiniteState,   ///< update: t or the state is not finite; the previous policy is kept
  kSolverFailed,     ///< update: the SQP result is not usable; the previous policy is kept
  kInternalError,    ///< update: an exception inside the OCP set-up; previous policy kept
};

/// "ok", "command_clamped", ... (snake case of the enumerator).
inline const char* to_string(MpcStatus status) {
  switch (status) {
    case MpcStatus::kOk: return "ok";
    case MpcStatus::kCommandClamped: return "command_clamped";
    case MpcStatus::kInvalidCommand: return "invalid_command";
    case MpcStatus::kUnknownGait: return "unknown_gait";
    case MpcStatus::kInvalidRequest: return "invalid_request";
    case MpcStatus::kNonFiniteState: return "non_finite_state";
    case MpcStatus::kSolverFailed: return "solver_failed";
    case MpcStatus::kInternalError: return "internal_error";
  }
  return "unknown";
}

/// Statistics of the last update().
struct MpcUpdateInfo {
  MpcStatus status = MpcStatus::kOk;              ///< of the update
  SqpStatus sqp_status = SqpStatus::kMaxIterations;  ///< of its solve (if one ran)
  int sqp_iterations = 0;                         ///< QP steps taken
  double solve_ms = 0.0;                          ///< wall time of the SQP solve (ms)
  double update_ms = 0.0;                         ///< wall time of the whole update (ms)
  double cost = 0.0;                              ///< φ of the returned iterate
  double constraint_violation = 0.0;              ///< θ of the returned iterate
  double time = 0.0;                              ///< t of the update (s)
  long updates = 0;                               ///< update() calls since construction
  long failures = 0;                              ///< updates with kSolverFailed/kInternalError
};

/// The MPC loop (see the file comment).
class Mpc {
 public:
  /// Builds the OCP for @p model / @p legs with @p task (which also chooses the centroidal
  /// model), one SQP solver (settings.sqp) and the gait clock over @p gaits running
  /// settings.initial_gait from @p start_time (s) with settings.gait_switch_lead_time.
  /// Allocates everything. Throws std::invalid_argument for invalid settings or an unknown
  /// initial gait.
  Mpc(const RobotModel& model, const LegFrames& legs, const TaskSettings& task,
      const GaitLibrary& gaits, const MpcSettings& settings, double start_time = 0.0);
  ~Mpc();

  Mpc(const Mpc&) = delete;
  Mpc& operator=(const Mpc&) = delete;

  /// Sets the requested velocity command (heading frame: forward, lateral, yaw rate), clamped
  /// to the task's command limits (kCommandClamped if it had to be). From the next update on
  /// the tracked command approaches it with settings().command_acceleration (trackedCommand()).
  /// A non-finite component → kInvalidCommand and the previous command stays.
  MpcStatus setCommand(const VelocityCommand& command);

  /// Requests gait @p name at time @p t (switches at the first cycle boundary of the running
  /// gait at or after t + settings().gait_switch_lead_time, GaitSchedule::requestGait); the
  /// switch time goes to @p switch_time if given. Unknown name →
  /// kUnknownGait with lastError() naming the known gaits; a time before the clock's start or
  /// not finite → kInvalidRequest. Nothing changes on an error.
  MpcStatus requestGait(const std::string& name, double t, double* switch_time = nullptr);

  /// One MPC update at time @p t (s) from the measured OCP state @p s_measured (24, see
  /// state_input_layout.h; WholeBodyController::measuredState computes it). Returns the policy
  /// (the new one on success, the previous one otherwise; see info().status). The guess is the
  /// previous plan shifted to t, or — before the first success, after resetWarmStart(), or when
  /// the previous plan ended before t — the standing guess solved with initial_sqp_iterations.
  const Policy& update(double t, const StateVector& s_measured);

  /// The current policy (valid once an update succeeded).
  const Policy& policy() const { return policy_; }
  /// Statistics of the last update().
  const MpcUpdateInfo& info() const { return info_; }
  /// The external force the OCP's dynamics include (world, N; see estimateExternalForce).
  const Eigen::Vector3d& externalForce() const { return external_force_; }
  /// The requested command (after clamping): the target of the tracked command.
  const VelocityCommand& command() const { return command_; }
  /// The command the last update's reference started from: command() approached with
  /// settings().command_acceleration (zero before the first update).
  const VelocityCommand& trackedCommand() const { return tracked_command_; }
  /// Message of the last error status (unknown gait: lists the known gaits).
  const std::string& lastError() const { return last_error_; }
  /// The gait clock.
  const GaitSchedule& gaitSchedule() const { return gaits_; }
  /// The OCP (set up at the last update's t).
  const LocomotionProblem& problem() const { return *problem_; }
  /// The mode schedule of the last update's horizon.
  const ModeSchedule& modeSchedule() const { return modes_; }
  /// The settings.
  const MpcSettings& settings() const { return settings_; }
  /// The task actually used (TaskSettings with the centroidal model of the settings).
  const TaskSettings& task() const { return task_; }
  /// Forgets the previous solution: the next update starts again from the standing guess.
  void resetWarmStart() { policy_.valid = false; }

 private:
  // The external force at the CoM that the contact forces do not explain (a payload, a model
  // error, a steady push), as integral action on the CoM velocity: the previous plan predicted
  // v_com(t); the measured one differs by e after the plan's age τ = t − t_plan, so the force
  // the plan lacked is about m e / τ. The estimate adds settings.external_force_estimate.gain
  // of it per update (the plans include the estimate, so this is a first-order filter toward
  // the true force), clamped per axis; the OCP's dynamics and input reference use it.
  void estimateExternalForce(double t, const StateVector& s_measured);

  void fillPolicy(const SqpResult& result);

  MpcSettings settings_;
  TaskSettings task_;
  std::unique_ptr<LocomotionProblem> problem_;
  std::unique_ptr<SqpSolver> solver_;  // one solver and thread pool, both iteration counts
  GaitSchedule gaits_;
  ModeSchedule modes_;
  Eigen::Vector3d external_force_ = Eigen::Vector3d::Zero();  // estimateExternalForce()
  VelocityCommand command_;          // requested, clamped
  VelocityCommand tracked_command_;  // at the last update (command_ramp.h)
  double last_update_time_ = 0.0;
  bool has_update_time_ = false;
  Policy policy_;
  PolicySample sample_;  // scratch of estimateExternalForce()
  MpcUpdateInfo info_;
  std::vector<double> times_;
  std::vector<ContactFlags> contacts_;
  std::vector<Eigen::VectorXd> x_guess_, u_guess_;
  Eigen::VectorXd x0_;
  std::string last_error_;
};

}  // namespace legged_nmpc
