#pragma once
/// @file closed_loop.h
/// The lockstep closed loop of a scenario: MuJoCo (1 kHz) + MPC (at its rate, with a latency
/// model) + whole-body controller (every step). The simulator waits for the controller, so a
/// run with a fixed latency is deterministic and reproducible on any machine.
///
/// One control step k (t = k·dt) reads top to bottom:
///   1. scenario events due at t: command entries (setCommand, requestGait), pushes;
///   2. state estimate from the robot's own sensors (estimation/state_estimator.h: IMU, joint
///      encoders, joint torques, and the active plan's contacts at t); with the estimator
///      "ground_truth" (comparisons only) the simulator's true base state and contacts instead;
///   3. latency model: a pending policy whose release step has come becomes active;
///   4. MPC, every round(1 / (rate · dt)) steps: update(t, s_measured) on the state at t; the
///      policy becomes active at t + latency (policy_delay.h). The very first solve (t = 0)
///      is active at once: a robot's controller is started before it is asked to move;
///   5. WBC: torques from the active policy, the state at t and the estimated foot contacts (an
///      unusable estimate puts the WBC in its safe mode, as an invalid policy does);
///   6. sim.step(τ); the step is logged and checked for a fall (the run stops at a fall).
///
/// The closed loop uses the MuJoCo wrapper (legged_nmpc::sim; src/runner/closed_loop.cpp): it is
/// for the apps and tests, not for the MuJoCo-free core.

#include <Eigen/Core>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "legged_nmpc/control/wbc_settings.h"
#include "legged_nmpc/control/whole_body_controller.h"
#include "legged_nmpc/estimation/estimation_types.h"
#include "legged_nmpc/estimation/state_estimator.h"
#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/mpc/mpc_settings.h"
#include "legged_nmpc/mpc/policy.h"
#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/gait/gait.h"
#include "legged_nmpc/ocp/task_settings.h"
#include "legged_nmpc/runner/policy_delay.h"
#include "legged_nmpc/runner/run_metrics.h"
#include "legged_nmpc/runner/scenario.h"
#include "legged_nmpc/sim/sim_settings.h"

namespace legged_nmpc {

// Held behind std::unique_ptr (src/runner/closed_loop.cpp includes them): users of mpc() and
// sim() include legged_nmpc/mpc/mpc.h and legged_nmpc/sim/mujoco_sim.h themselves.
class Mpc;
class MujocoSim;

/// Where the closed loop finds the robot, the task, the gaits, the controllers and the scene.
struct ClosedLoopFiles {
  std::string robot_yaml;  ///< config/anymal_c/robot.yaml
  std::string task_yaml;   ///< config/anymal_c/task.yaml
  std::string gaits_yaml;  ///< config/anymal_c/gaits.yaml
  std::string wbc_yaml;    ///< config/anymal_c/wbc.yaml
  std::string mpc_yaml;    ///< config/anymal_c/mpc.yaml
  std::string estimator_yaml;  ///< config/anymal_c/estimator.yaml
  std::string sensors_yaml;    ///< config/anymal_c/sensors.yaml
  std::string scene_xml;   ///< urdf/scene.xml

  /// The files of a source tree or an installed share directory @p root.
  static ClosedLoopFiles fromRoot(const std::string& root);
};

/// Everything loaded and validated, nothing constructed yet (so a run never starts
/// half-configured: all parsing errors come out of loadClosedLoopConfig).
struct ClosedLoopConfig {
  LegFrames legs;
  TaskSettings task;
  GaitLibrary gaits;
  WbcSettings wbc;
  MpcSettings mpc;   ///< mpc.yaml with the scenario's overrides applied
  EstimatorSettings estimator;  ///< estimator.yaml, kind overridden by the scenario's estimator
  SimSettings sim;   ///< defaults with the scenario's knobs applied
  Scenario scenario;
  /// CSV log period in control steps (10 = 100 Hz at 1 kHz).
  int log_every_steps = 10;
};

/// Loads every file and the scenario @p scenario_yaml, applies the overrides and validates
/// everything. Throws ConfigError / std::invalid_argument naming the file and the key.
ClosedLoopConfig loadClosedLoopConfig(const ClosedLoopFiles& files,
                                      const std::string& scenario_yaml);

class ClosedLoop;

/// What an observer of a run (a live viewer, a teleoperation front end) may ask of the loop
/// after a step; applied before the next step. Empty = nothing.
struct ClosedLoopRequest {
  std::optional<Eigen::Vector3d> command;  ///< new (vx, vy, wz) command, heading frame
  std::string gait;                        ///< gait to switch to ("" = none)
  std::optional<Eigen::Vector3d> push_force;  ///< world-frame force on the base (N) ...
  double push_duration = 0.0;                 ///< ... for this long (s)
  bool stop = false;                          ///< end the run now (metrics cover what ran)
};

/// Called after every control step of ClosedLoop::run(). It sees the whole loop (simulator,
/// MPC, WBC, estimator) read-only and the step's sample; through @p request it can drive the
/// robot. An observer that never fills the request does not change the run at all (the loop is
/// deterministic with or without it).
class ClosedLoopObserver {
 public:
  virtual ~ClosedLoopObserver() = default;
  virtual void afterStep(const ClosedLoop& loop, const RunSample& sample,
                         ClosedLoopRequest* request) = 0;
};

/// The result of a run.
struct ClosedLoopResult {
  RunMetrics metrics;
  std::vector<RunSample> samples;  ///< one per control step
};

/// The closed loop of one scenario (see the file comment).
class ClosedLoop {
 public:
  /// Builds the model, MPC, WBC and simulator from @p config (already validated).
  explicit ClosedLoop(const ClosedLoopConfig& config);
  ~ClosedLoop();

  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  /// @p config if its parts agree; throws std::invalid_argument naming the keys otherwise (a
  /// WBC that applies feedback gains needs an MPC that computes them).
  static const ClosedLoopConfig& checkedConfig(const ClosedLoopConfig& config);

  /// Runs the scenario; writes DIR/log.csv and DIR/metrics.json if @p out_dir is not empty
  /// (the directory must exist). Throws std::runtime_error if a file cannot be written. An
  /// @p observer is called after every step (see ClosedLoopObserver).
  ClosedLoopResult run(const std::string& out_dir = "", ClosedLoopObserver* observer = nullptr);

  const Mpc& mpc() const { return *mpc_; }
  const WholeBodyController& wbc() const { return wbc_; }
  const MujocoSim& sim() const { return *sim_; }
  /// The policy the WBC is tracking now (after the latency model).
  const Policy& activePolicy() const { return delay_.active(); }
  const ClosedLoopConfig& config() const { return config_; }
  /// The state estimator (null when the run uses the ground truth).
  const StateEstimator* estimator() const { return estimator_.get(); }
  const RobotModel& model() const { return model_; }

 private:
  bool estimateState(double t);
  void writeCsvHeader(std::FILE* f) const;
  void writeCsvRow(std::FILE* f, const RunSample& s, const std::string& gait,
                   WbcStatus wbc_status) const;

  ClosedLoopConfig config_;
  RobotModel model_;
  std::unique_ptr<Mpc> mpc_;  // by pointer: closed_loop.h does not pull in mpc.h ...
  WholeBodyController wbc_;
  std::unique_ptr<MujocoSim> sim_;  // ... nor mujoco_sim.h
  PolicyDelay delay_;
  std::unique_ptr<StateEstimator> estimator_;  // null: the controllers read the ground truth
  SensorSample sensor_sample_;
  ContactFlags measured_contacts_ = ContactFlags::stance();
  Policy no_policy_;  // never valid: what the WBC is given when the estimate is unusable
  Eigen::VectorXd q_, v_;
};

}  // namespace legged_nmpc
