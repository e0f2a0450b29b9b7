// Compiled once in the core: LocomotionProblem is not a template and its stage evaluations are
// virtual (called through ShootingProblem), so nothing gains from inlining them into callers.
#include "legged_nmpc/ocp/locomotion_problem.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "legged_nmpc/common/check.h"
#include "legged_nmpc/model/robot_model.h"

namespace legged_nmpc {

LocomotionProblem::LocomotionProblem(const RobotModel& model, const LegFrames& legs,
                                     const TaskSettings& settings)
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

void LocomotionProblem::setup(double t0, const StateVector& x_now, const ModeSchedule& modes,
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

std::unique_ptr<ShootingWorkspace> LocomotionProblem::makeWorkspace() const {
  return std::make_unique<LocomotionWorkspace>(params_, kind_);
}

bool LocomotionProblem::approximateStage(int k, const Eigen::VectorXd& x_k,
                                         const Eigen::VectorXd& u_k, const Eigen::VectorXd& x_next,
                                         ShootingWorkspace& workspace, LqStage* stage,
                                         StageEvaluation* value) const {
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

bool LocomotionProblem::evaluateStage(int k, const Eigen::VectorXd& x_k, const Eigen::VectorXd& u_k,
                                      const Eigen::VectorXd& x_next, ShootingWorkspace& workspace,
                                      StageEvaluation* value) const {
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

bool LocomotionProblem::approximateTerminal(const Eigen::VectorXd& x_N,
                                            ShootingWorkspace& workspace, LqTerminal* terminal,
                                            StageEvaluation* value) const {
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

bool LocomotionProblem::evaluateTerminal(const Eigen::VectorXd& x_N, ShootingWorkspace& workspace,
                                         StageEvaluation* value) const {
  if (x_N.size() != kStateDim) return false;
  auto& ws = static_cast<LocomotionWorkspace&>(workspace);
  ws.s = x_N;
  if (!ws.s.allFinite()) return false;
  *value = StageEvaluation{};
  value->cost = cost_.terminalValue(ws.s, s_ref_.back());
  return std::isfinite(value->cost);
}

StateVector LocomotionProblem::standingState(double x, double y, double yaw) const {
  StateVector s = StateVector::Zero();
  s.segment<3>(state_index::kBasePosition) << x, y, nominal_base_height_;
  s(state_index::kBaseOrientation) = yaw;
  s.segment<kNumJoints>(state_index::kJointPositions) = default_joints_;
  return s;
}

void LocomotionProblem::idealGuess(const StateVector& state, std::vector<Eigen::VectorXd>* x,
                                   std::vector<Eigen::VectorXd>* u) const {
  const int n = horizon();
  x->assign(static_cast<std::size_t>(n + 1), state);
  InputVector u0;
  references_.inputReference(ContactFlags::stance(), &u0);
  u->assign(static_cast<std::size_t>(n), u0);
}

void LocomotionProblem::referenceGuess(std::vector<Eigen::VectorXd>* x,
                                       std::vector<Eigen::VectorXd>* u) const {
  const int n = horizon();
  x->resize(static_cast<std::size_t>(n + 1));
  u->resize(static_cast<std::size_t>(n));
  (*x)[0] = x_now_;
  for (int k = 1; k <= n; ++k) (*x)[k] = s_ref_[k];
  for (int k = 0; k < n; ++k) (*u)[k] = u_ref_[k];
}

void LocomotionProblem::standingGaitGuess(const StateVector& state, std::vector<Eigen::VectorXd>* x,
                                          std::vector<Eigen::VectorXd>* u) const {
  const int n = horizon();
  x->assign(static_cast<std::size_t>(n + 1), state);
  u->resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) (*u)[k] = u_ref_[k];
}

JointLimits LocomotionProblem::jointLimitsOf(const RobotModel& model) {
  checkSize("model joints", model.nj(), kNumJoints, "the locomotion problem needs 12 joints");
  JointLimits limits;
  limits.position_lower = model.jointPositionLower();
  limits.position_upper = model.jointPositionUpper();
  limits.velocity = model.jointVelocityLimit();
  return limits;
}

}  // namespace legged_nmpc
