#pragma once
/// @file locomotion_problem.h
/// The locomotion optimal control problem of the paper (§2–4, eq. 15/17) as a ShootingProblem:
///
///   min  Σ_k Δt_k [ l(s_k, u_k) + barriers_k(s_k, u_k) ] + Φ(s_N)
///   s.t. s_0 = ŝ,  s_{k+1} = RK4_k(s_k, u_k),  h_k(s_k, u_k) = 0.
///
///  * Grid: N = round(T/dt) intervals (67), FIXED, with a node on every mode switch inside the
///    horizon (time_grid.h); the mode of interval k is the mode at its midpoint.
///  * Dynamics: CentroidalDynamics (full or SRBD) integrated by one RK4 step per interval with
///    exact sensitivities (rk4.h; the non-zero rows of ∂f/∂s are 3..11: L/m, p_WB, θ).
///  * Cost: tracking_cost.h, running cost INTEGRATED — weighted by the interval duration Δt_k,
///    as the reference toolbox does, so that the weights do not depend on the grid (a node moved
///    onto a switch, or a different dt, leaves the cost of a trajectory essentially unchanged).
///    The terminal cost Φ = ½ΔsᵀQΔs (eq. 7, same Q) is not weighted: it stands for the cost to
///    go beyond the horizon, and weighs as much as 1 s of running cost.
///  * Equalities (eq. 8): foot_constraints.h, from the contact flags of interval k, at node k
///    with the swing z-velocity and z-position references at t_k (of the swing containing the
///    interval) and the position error gain k_p of settings.swing.position_error_gain.
///  * Barriers (eq. 16, 17): soft_constraints.h, weighted by Δt_k like the running cost, and
///    recentered about s^REF_k, u^REF_k if settings.barrier_recentering. The terminal node has
///    no barrier and no equality (eq. 7 only).
///
/// Lifecycle: construct (allocates everything) → setup() per MPC update (allocation-free) → the
/// ShootingProblem calls (allocation-free, thread-safe with one workspace per thread).

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/ocp/dynamics/centroidal_dynamics.h"
#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/cost/foot_constraints.h"
#include "legged_nmpc/ocp/gait/mode_schedule.h"
#include "legged_nmpc/ocp/reference/reference_generator.h"
#include "legged_nmpc/ocp/cost/soft_constraints.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"
#include "legged_nmpc/ocp/reference/swing_trajectory_planner.h"
#include "legged_nmpc/ocp/task_settings.h"
#include "legged_nmpc/ocp/time_grid.h"
#include "legged_nmpc/ocp/cost/tracking_cost.h"
#include "legged_nmpc/solver/rk4.h"
#include "legged_nmpc/solver/shooting_problem.h"

namespace legged_nmpc {

class RobotModel;

/// Rows of ∂f/∂s of the centroidal dynamics that can be non-zero: 3..11 (L/m, p_WB, θ).
/// d/dt v_com = Σf/m + g depends on the inputs only and d/dt q_j = v_j (tested).
inline constexpr int kCentroidalDfdsRowBegin = CentroidalDynamics::kVaryingRowBegin;
inline constexpr int kCentroidalDfdsRowCount = CentroidalDynamics::kVaryingRowCount;
/// RK4 of the centroidal model, restricted to those rows.
using CentroidalRk4 =
    Rk4Integrator<kStateDim, kInputDim, kCentroidalDfdsRowBegin, kCentroidalDfdsRowCount>;

/// Adapts CentroidalDynamics to the pointer interface of Rk4Integrator. The integrator passes
/// its own Jacobian buffers, which only the dynamics writes: with @p constant_rows_written (a
/// flag that lives as long as that integrator and is used with this dynamics object only, e.g.
/// both in one LocomotionWorkspace) the first call writes the Jacobians in full and sets it,
/// later calls rewrite only their varying rows (CentroidalDynamics::linearizeVaryingRows()).
/// Without a flag every call writes them in full.
struct CentroidalRk4Adapter {
  CentroidalDynamics* dynamics;
  bool* constant_rows_written = nullptr;
  void flowMap(const StateVector& s, const InputVector& u, StateVector* f) {
    *f = dynamics->flowMap(s, u);
  }
  void linearize(const StateVector& s, const InputVector& u, StateVector* f, StateMatrix* dfds,
                 StateInputMatrix* dfdu) {
    if (constant_rows_written != nullptr && *constant_rows_written) {
      dynamics->linearizeVaryingRows(s, u, *f, *dfds, *dfdu);
      return;
    }
    dynamics->linearize(s, u, *f, *dfds, *dfdu);
    if (constant_rows_written != nullptr) *constant_rows_written = true;
  }
};

/// Per-thread scratch memory of LocomotionProblem.
class LocomotionWorkspace : public ShootingWorkspace {
 public:
  LocomotionWorkspace(const CentroidalModelParameters& params, CentroidalModelKind kind)
      : dynamics(params, kind) {}

  CentroidalDynamics dynamics;             ///< this thread's dynamics (owns its cache)
  CentroidalRk4 rk4;                       ///< this thread's integrator
  bool rk4_constant_rows_written = false;  ///< rk4's Jacobian buffers hold dynamics' constants
  StateVector s, s_next, s_pred;
  InputVector u;
  FootConstraints::Residual h;
  Eigen::Vector3d v;
  Matrix3xState dv_ds;
  Matrix3xState dp_ds;
  Matrix3xInput dv_du;
};

/// The locomotion OCP (file comment).
class LocomotionProblem : public ShootingProblem {
 public:
  /// Allocates everything. The centroidal model kind is settings.centroidal_model. Throws
  /// std::invalid_argument for a model that is not a 4-leg, 12-joint robot or bad settings.
  LocomotionProblem(const RobotModel& model, const LegFrames& legs, const TaskSettings& settings);

  // ---------------------------------------------------------------- per MPC update
  /// A constant external force at the CoM (world, N) in the dynamics of every stage and in the
  /// input reference (the stance feet carry m g − f_ext between them), from the next setup()
  /// on. Not thread-safe against concurrent stage evaluations (set it between solves).
  void setExternalForce(const Eigen::Vector3d& f_ext) {
    external_force_ = f_ext;
    references_.setExternalForce(f_ext);
  }
  const Eigen::Vector3d& externalForce() const { return external_force_; }

  /// Prepares the horizon [t0, t0 + T]: the time grid (nodes on the switches of @p modes), the
  /// contact flags per interval, the state/input references for @p command from @p x_now and
  /// the swing references: lift-off from the current foot heights of stance feet; touchdown,
  /// and the lift-off of feet already in swing, at the ground height under the feet, which on
  /// flat ground is the height of the LOWEST foot that is in stance at t0 (a stance foot can be
  /// above the ground, not below it), or the nominal foot height when no foot is in stance.
  /// Why measured and not nominal: with the position error gain the planned swing lands
  /// exactly at that height, and the robot's feet do not rest at the model's nominal foot
  /// height (the contact settles a few mm off it), so a nominal ground would make every swing
  /// land early or late by the offset over the touchdown velocity.
  /// Allocation-free. Throws std::invalid_argument for a non-finite t0.
  void setup(double t0, const StateVector& x_now, const ModeSchedule& modes,
             const VelocityCommand& command) {
    setup(t0, x_now, modes, CommandRamp::constant(command));
  }
  /// setup() with the command following @p command_ramp over the horizon (τ = 0 at t0;
  /// reference_generator.h): the MPC's acceleration-limited command. Also throws
  /// std::invalid_argument for a ramp acceleration that is not > 0.
  void setup(double t0, const StateVector& x_now, const ModeSchedule& modes,
             const CommandRamp& command_ramp);

  // ---------------------------------------------------------------- ShootingProblem
  int stateDim() const override { return kStateDim; }
  int inputDim() const override { return kInputDim; }
  int horizon() const override { return grid_.numIntervals(); }
  int maxEqualityConstraints() const override { return kMaxFootConstraints; }
  double nodeTime(int k) const override { return grid_.time(k); }

  std::unique_ptr<ShootingWorkspace> makeWorkspace() const override;

  bool approximateStage(int k, const Eigen::VectorXd& x_k, const Eigen::VectorXd& u_k,
                        const Eigen::VectorXd& x_next, ShootingWorkspace& workspace,
                        LqStage* stage, StageEvaluation* value) const override;

  bool evaluateStage(int k, const Eigen::VectorXd& x_k, const Eigen::VectorXd& u_k,
                     const Eigen::VectorXd& x_next, ShootingWorkspace& workspace,
                     StageEvaluation* value) const override;

  bool approximateTerminal(const Eigen::VectorXd& x_N, ShootingWorkspace& workspace,
                           LqTerminal* terminal, StageEvaluation* value) const override;

  bool evaluateTerminal(const Eigen::VectorXd& x_N, ShootingWorkspace& workspace,
                        StageEvaluation* value) const override;

  // ---------------------------------------------------------------- helpers for users
  /// The standing state: zero momentum, base at (@p x, @p y, nominal height), level with yaw
  /// @p yaw, joints at the default posture.
  StateVector standingState(double x = 0.0, double y = 0.0, double yaw = 0.0) const;
  /// The "ideal guess" of paper §4.2: @p state (standing) at every node and m·g/4 on every foot
  /// (z), zero joint velocities, at every stage, whatever the gait.
  void idealGuess(const StateVector& state, std::vector<Eigen::VectorXd>* x,
                  std::vector<Eigen::VectorXd>* u) const;
  /// A reference-based guess for walking: x_0 = the setup state, x_k = s^REF(t_k) for k ≥ 1 (the
  /// joints at the default posture), u_k = u^REF_k (forces of the gait, zero joint velocities).
  void referenceGuess(std::vector<Eigen::VectorXd>* x, std::vector<Eigen::VectorXd>* u) const;
  /// The setup state, guesses of @p x (standing at every node) with the input reference of
  /// each interval's contacts: a feasible-looking start for a gait from standing.
  void standingGaitGuess(const StateVector& state, std::vector<Eigen::VectorXd>* x,
                         std::vector<Eigen::VectorXd>* u) const;

  /// Contact flags of interval k (0..N−1).
  ContactFlags contactFlags(int k) const { return contacts_[static_cast<std::size_t>(k)]; }
  /// s^REF at node k (0..N).
  const StateVector& stateReference(int k) const { return s_ref_[static_cast<std::size_t>(k)]; }
  /// u^REF of interval k (0..N−1).
  const InputVector& inputReference(int k) const { return u_ref_[static_cast<std::size_t>(k)]; }
  /// Swing z-velocity references v^REF at node k for each leg (0 for stance legs) (4, m/s).
  const Eigen::Vector4d& swingVelocityReference(int k) const {
    return swing_ref_[static_cast<std::size_t>(k)].z_velocity;
  }
  /// Swing z-position references z^REF at node k for each leg (4, m): the height profile of the
  /// swing containing interval k for swing legs, the stance height for stance legs (there it
  /// enters no constraint).
  const Eigen::Vector4d& swingPositionReference(int k) const {
    return swing_ref_[static_cast<std::size_t>(k)].z_position;
  }
  /// Both swing references of node k, as the foot constraints use them.
  const SwingConstraintReference& swingConstraintReference(int k) const {
    return swing_ref_[static_cast<std::size_t>(k)];
  }
  /// Swing z reference of @p leg at @p t (m): the spline in swing, the stance height otherwise.
  double swingHeightReference(int leg, double t) const { return swing_.zReference(leg, t); }
  /// The swing planner of the current horizon.
  const SwingTrajectoryPlanner& swingPlanner() const { return swing_; }
  /// The time grid of the current horizon.
  const TimeGrid& timeGrid() const { return grid_; }
  /// Duration of interval k (s).
  double intervalDuration(int k) const { return grid_.duration(k); }
  /// The state the current horizon was set up from.
  const StateVector& initialState() const { return x_now_; }
  /// The reference generator (with the clamped command ramp of the current horizon).
  const ReferenceGenerator& referenceGenerator() const { return references_; }
  /// The tracking cost.
  const TrackingCost& trackingCost() const { return cost_; }
  /// The soft constraints.
  const SoftConstraints& softConstraints() const { return soft_; }
  /// The settings.
  const TaskSettings& settings() const { return settings_; }
  /// Centroidal model kind.
  CentroidalModelKind centroidalModelKind() const { return kind_; }
  /// Parameters to build a CentroidalDynamics of the same robot (one per thread).
  const CentroidalModelParameters& dynamicsParameters() const { return params_; }
  /// Total mass (kg).
  double mass() const { return references_.mass(); }
  /// Foot height above flat ground at the standing posture (m).
  double nominalFootHeight() const { return nominal_foot_height_; }
  /// The foot height at which the swings of the current horizon touch down (m, world z; see
  /// setup()).
  double groundHeight() const { return ground_height_; }

  /// The URDF joint limits of @p model in the layout of q_j / v_j.
  static JointLimits jointLimitsOf(const RobotModel& model);

 private:
  TaskSettings settings_;
  CentroidalModelParameters params_;
  CentroidalModelKind kind_;
  CentroidalDynamics setup_dynamics_;  // setup() only (not used by the concurrent calls)
  Eigen::Vector3d external_force_ = Eigen::Vector3d::Zero();  // setExternalForce()
  TrackingCost cost_;
  SoftConstraints soft_;
  ReferenceGenerator references_;
  SwingTrajectoryPlanner swing_;
  TimeGrid grid_;
  Eigen::Matrix<double, kNumJoints, 1> default_joints_;
  double nominal_base_height_ = 0.0;
  double nominal_foot_height_ = 0.0;
  double ground_height_ = 0.0;
  StateVector x_now_ = StateVector::Zero();
  std::vector<double> switches_;
  std::vector<ContactFlags> contacts_;
  std::vector<StateVector> s_ref_;
  std::vector<InputVector> u_ref_;
  std::vector<SwingConstraintReference> swing_ref_;
};

}  // namespace legged_nmpc
