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
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/ocp/centroidal_dynamics.h"
#include "legged_nmpc/ocp/contact_flags.h"
#include "legged_nmpc/ocp/foot_constraints.h"
#include "legged_nmpc/ocp/mode_schedule.h"
#include "legged_nmpc/ocp/reference_generator.h"
#include "legged_nmpc/ocp/soft_constraints.h"
#include "legged_nmpc/ocp/state_input_layout.h"
#include "legged_nmpc/ocp/swing_trajectory_planner.h"
#include "legged_nmpc/ocp/task_settings.h"
#include "legged_nmpc/ocp/time_grid.h"
#include "legged_nmpc/ocp/tracking_cost.h"
#include "legged_nmpc/solver/rk4.h"
#include "legged_nmpc/solver/shooting_problem.h"

namespace legged_nmpc {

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
  LocomotionProblem(const RobotModel& model, const LegFrames& legs, const TaskSettings& settings)
      : settings_((settings.validate(), settings)),
        params_(centroidalModelParameters(model, legs.default_joint_positions)),
        kind_(settings.centroidal_model),
        setup_dynamics_(params_, kind_),
        cost_(settings.weights, nominalLegJacobians(model, legs)),
        soft_(jointLimitsOf(model), settings.joint_limits.position, settings.joint_limits.velocity,
              settings.friction_cone, settings.barrier, settings.friction_cone_curvature,
              settings.barrier_recentering),
        references_(setup_dynamics_.mass(), legs.nominal_base_height,
                    legs.default_joint_positions, settings.commands),
        swing_(settings.swing),
        grid_(settings.numIntervals(), settings.horizon) {
    const int n = grid_.numIntervals();
    contacts_.assign(static_cast<std::size_t>(n), ContactFlags::stance());
    s_ref_.assign(static_cast<std::size_t>(n + 1), StateVector::Zero());
    u_ref_.assign(static_cast<std::size_t>(n), InputVector::Zero());
    swing_ref_.assign(static_cast<std::size_t>(n), SwingConstraintReference{});
    switches_.reserve(256);
    default_joints_ = legs.default_joint_positions;
    nominal_base_height_ = legs.nominal_base_height;
    // Foot height above the ground when standing at the nominal height (the foot frame may sit
    // above the contact point): the touchdown height of the swing planner on flat ground.
    const StateVector standing = standingState();
    nominal_foot_height_ = 0.0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      nominal_foot_height_ += setup_dynamics_.footPosition(standing, leg).z() / kNumLegs;
    }
    setup(0.0, standing, ModeSchedule(), VelocityCommand{});
  }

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
             const CommandRamp& command_ramp) {
    if (!std::isfinite(t0)) throw std::invalid_argument("LocomotionProblem::setup: t0 not finite");
    if (!(command_ramp.acceleration.linear > 0.0 && command_ramp.acceleration.yaw > 0.0)) {
      throw std::invalid_argument("LocomotionProblem::setup: ramp accelerations must be > 0");
    }
    const double t1 = t0 + settings_.horizon;
    modes.switchTimes(t0, t1, &switches_);
    grid_.build(t0, switches_);
    references_.reset(t0, x_now, command_ramp, 0.0);
    std::array<double, kNumLegs> liftoff{};
    std::array<double, kNumLegs> ground{};
    double z_ground = std::numeric_limits<double>::infinity();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (modes.inContact(leg, t0)) {
        liftoff[leg] = setup_dynamics_.footPosition(x_now, leg).z();
        z_ground = std::min(z_ground, liftoff[leg]);
      }
    }
    if (!std::isfinite(z_ground)) z_ground = nominal_foot_height_;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      ground[leg] = z_ground;
      if (!modes.inContact(leg, t0)) liftoff[leg] = z_ground;
    }
    ground_height_ = z_ground;
    swing_.update(modes, t0, t1, liftoff, ground);
    const int n = grid_.numIntervals();
    for (int k = 0; k < n; ++k) {
      const double tm = grid_.midpoint(k);
      const double tk = grid_.time(k);
      const ContactFlags c = modes.contactFlagsAt(tm);
      contacts_[k] = c;
      references_.stateReference(tk, &s_ref_[k]);
      references_.inputReference(c, &u_ref_[k]);
      SwingConstraintReference& ref = swing_ref_[k];
      for (int leg = 0; leg < kNumLegs; ++leg) {
        double vz = 0.0;
        double z = swing_.zReference(leg, tk);
        if (c.inSwing(leg)) {
          if (const SwingPhase* swing = swing_.swingAt(leg, tm)) {
            vz = swing->velocity(tk);
            z = swing->height(tk);
          }
        }
        ref.z_velocity(leg) = vz;
        ref.z_position(leg) = z;
      }
    }
    references_.stateReference(grid_.time(n), &s_ref_[n]);
    x_now_ = x_now;
  }

  // ---------------------------------------------------------------- ShootingProblem
  int stateDim() const override { return kStateDim; }
  int inputDim() const override { return kInputDim; }
  int horizon() const override { return grid_.numIntervals(); }
  int maxEqualityConstraints() const override { return kMaxFootConstraints; }
  double nodeTime(int k) const override { return grid_.time(k); }

  std::unique_ptr<ShootingWorkspace> makeWorkspace() const override {
    return std::make_unique<LocomotionWorkspace>(params_, kind_);
  }

  bool approximateStage(int k, const Eigen::VectorXd& x_k, const Eigen::VectorXd& u_k,
                        const Eigen::VectorXd& x_next, ShootingWorkspace& workspace,
                        LqStage* stage, StageEvaluation* value) const override {
    if (x_k.size() != kStateDim || u_k.size() != kInputDim || x_next.size() != kStateDim ||
        stage->A.rows() != kStateDim || stage->A.cols() != kStateDim ||
        stage->B.rows() != kStateDim || stage->B.cols() != kInputDim) {
      return false;
    }
    auto& ws = static_cast<LocomotionWorkspace&>(workspace);
    ws.dynamics.setExternalForce(external_force_);
    ws.s = x_k;
    ws.u = u_k;
    if (!ws.s.allFinite() || !ws.u.allFinite() || !x_next.allFinite()) return false;
    const double dt = grid_.duration(k);
    const ContactFlags contacts = contacts_[k];
    // Foot constraints first: they linearize the dynamics at (s, u), which is also RK4's first
    // stage, so the step below reuses CentroidalDynamics' cache instead of linearizing twice.
    const int nc = numFootConstraints(contacts);
    stage->setNumConstraints(nc);
    FootConstraints::linearize(ws.dynamics, ws.s, ws.u, contacts, swing_ref_[k],
                               settings_.swing.position_error_gain, stage->C(), stage->D(),
                               stage->e(), &ws.v, &ws.dv_ds, &ws.dv_du, &ws.dp_ds);
    CentroidalRk4Adapter adapter{&ws.dynamics, &ws.rk4_constant_rows_written};
    // Straight into the stage's storage (24 x 24 each, sized by the LqProblem).
    Eigen::Map<StateMatrix> A(stage->A.data());
    Eigen::Map<StateInputMatrix> B(stage->B.data());
    ws.rk4.stepWithSensitivities(adapter, ws.s, ws.u, dt, &ws.s_pred, &A, &B);
    stage->b = ws.s_pred - x_next;

    stage->Q.setZero();
    stage->S.setZero();
    stage->R.setZero();
    stage->q.setZero();
    stage->r.setZero();
    cost_.addStateQuadratic(dt, ws.s, s_ref_[k], stage->Q, stage->q);
    cost_.addInputQuadratic(dt, ws.u, u_ref_[k], stage->R, stage->r);
    double penalty = soft_.addStateQuadratic(dt, ws.s, s_ref_[k], stage->Q, stage->q);
    penalty += soft_.addInputQuadratic(dt, ws.u, u_ref_[k], contacts, stage->R, stage->r);
    value->cost = dt * (cost_.value(ws.s, s_ref_[k], ws.u, u_ref_[k]) + penalty);

    value->dynamics_defect_sq = stage->b.squaredNorm();
    value->equality_sq = stage->e().squaredNorm();
    // NaN and Inf propagate through a sum: one vectorized sum per matrix checks them all at a
    // fraction of the cost of Eigen's allFinite() (which was ~4 % of an SQP iteration). Finite
    // entries whose sum overflows (~1e300) are rejected too, rightly for a QP.
    const double sum = stage->A.sum() + stage->B.sum() + stage->S.sum() + stage->Q.sum() +
                       stage->R.sum() + stage->q.sum() + stage->r.sum() + stage->C().sum() +
                       stage->D().sum();
    return std::isfinite(value->cost) && std::isfinite(value->dynamics_defect_sq) &&
           std::isfinite(value->equality_sq) && std::isfinite(sum);
  }

  bool evaluateStage(int k, const Eigen::VectorXd& x_k, const Eigen::VectorXd& u_k,
                     const Eigen::VectorXd& x_next, ShootingWorkspace& workspace,
                     StageEvaluation* value) const override {
    if (x_k.size() != kStateDim || u_k.size() != kInputDim || x_next.size() != kStateDim) {
      return false;
    }
    auto& ws = static_cast<LocomotionWorkspace&>(workspace);
    ws.dynamics.setExternalForce(external_force_);
    ws.s = x_k;
    ws.u = u_k;
    ws.s_next = x_next;
    if (!ws.s.allFinite() || !ws.u.allFinite() || !ws.s_next.allFinite()) return false;
    const double dt = grid_.duration(k);
    const ContactFlags contacts = contacts_[k];
    // Foot constraints first: RK4's first stage then reuses the dynamics evaluated at (s, u).
    const int nc = FootConstraints::evaluate(ws.dynamics, ws.s, ws.u, contacts, swing_ref_[k],
                                             settings_.swing.position_error_gain, &ws.h);
    value->equality_sq = ws.h.head(nc).squaredNorm();
    CentroidalRk4Adapter adapter{&ws.dynamics};
    ws.rk4.step(adapter, ws.s, ws.u, dt, &ws.s_pred);
    value->dynamics_defect_sq = (ws.s_pred - ws.s_next).squaredNorm();
    value->cost = dt * (cost_.value(ws.s, s_ref_[k], ws.u, u_ref_[k]) +
                        soft_.stateValue(ws.s, s_ref_[k]) +
                        soft_.inputValue(ws.u, u_ref_[k], contacts));
    return std::isfinite(value->cost) && std::isfinite(value->dynamics_defect_sq) &&
           std::isfinite(value->equality_sq);
  }

  bool approximateTerminal(const Eigen::VectorXd& x_N, ShootingWorkspace& workspace,
                           LqTerminal* terminal, StageEvaluation* value) const override {
    if (x_N.size() != kStateDim) return false;
    auto& ws = static_cast<LocomotionWorkspace&>(workspace);
    ws.s = x_N;
    if (!ws.s.allFinite()) return false;
    const StateVector& ref = s_ref_.back();
    terminal->Q.setZero();
    terminal->q.setZero();
    cost_.addStateQuadratic(1.0, ws.s, ref, terminal->Q, terminal->q);
    *value = StageEvaluation{};
    value->cost = cost_.terminalValue(ws.s, ref);
    return std::isfinite(value->cost);
  }

  bool evaluateTerminal(const Eigen::VectorXd& x_N, ShootingWorkspace& workspace,
                        StageEvaluation* value) const override {
    if (x_N.size() != kStateDim) return false;
    auto& ws = static_cast<LocomotionWorkspace&>(workspace);
    ws.s = x_N;
    if (!ws.s.allFinite()) return false;
    *value = StageEvaluation{};
    value->cost = cost_.terminalValue(ws.s, s_ref_.back());
    return std::isfinite(value->cost);
  }

  // ---------------------------------------------------------------- helpers for users
  /// The standing state: zero momentum, base at (@p x, @p y, nominal height), level with yaw
  /// @p yaw, joints at the default posture.
  StateVector standingState(double x = 0.0, double y = 0.0, double yaw = 0.0) const {
    StateVector s = StateVector::Zero();
    s.segment<3>(state_index::kBasePosition) << x, y, nominal_base_height_;
    s(state_index::kBaseOrientation) = yaw;
    s.segment<kNumJoints>(state_index::kJointPositions) = default_joints_;
    return s;
  }
  /// The "ideal guess" of paper §4.2: @p state (standing) at every node and m·g/4 on every foot
  /// (z), zero joint velocities, at every stage, whatever the gait.
  void idealGuess(const StateVector& state, std::vector<Eigen::VectorXd>* x,
                  std::vector<Eigen::VectorXd>* u) const {
    const int n = horizon();
    x->assign(static_cast<std::size_t>(n + 1), state);
    InputVector u0;
    references_.inputReference(ContactFlags::stance(), &u0);
    u->assign(static_cast<std::size_t>(n), u0);
  }
  /// A reference-based guess for walking: x_0 = the setup state, x_k = s^REF(t_k) for k ≥ 1 (the
  /// joints at the default posture), u_k = u^REF_k (forces of the gait, zero joint velocities).
  void referenceGuess(std::vector<Eigen::VectorXd>* x, std::vector<Eigen::VectorXd>* u) const {
    const int n = horizon();
    x->resize(static_cast<std::size_t>(n + 1));
    u->resize(static_cast<std::size_t>(n));
    (*x)[0] = x_now_;
    for (int k = 1; k <= n; ++k) (*x)[k] = s_ref_[k];
    for (int k = 0; k < n; ++k) (*u)[k] = u_ref_[k];
  }
  /// The setup state, guesses of @p x (standing at every node) with the input reference of
  /// each interval's contacts: a feasible-looking start for a gait from standing.
  void standingGaitGuess(const StateVector& state, std::vector<Eigen::VectorXd>* x,
                         std::vector<Eigen::VectorXd>* u) const {
    const int n = horizon();
    x->assign(static_cast<std::size_t>(n + 1), state);
    u->resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) (*u)[k] = u_ref_[k];
  }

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
  static JointLimits jointLimitsOf(const RobotModel& model) {
    checkSize("model joints", model.nj(), kNumJoints, "the locomotion problem needs 12 joints");
    JointLimits limits;
    limits.position_lower = model.jointPositionLower();
    limits.position_upper = model.jointPositionUpper();
    limits.velocity = model.jointVelocityLimit();
    return limits;
  }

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
