// Compiled once in the core: WholeBodyController is not a template; compute() runs once per
// control step and gains nothing from being inlined into its callers, which recompiled the
// model's kinematics and dynamics in every file that included this header.
#include "legged_nmpc/control/whole_body_controller.h"

#include <Eigen/LU>  // 3x3 inverse
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "legged_nmpc/common/check.h"
#include "legged_nmpc/model/centroidal.h"
#include "legged_nmpc/model/crba.h"
#include "legged_nmpc/model/kinematics.h"
#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/rnea.h"
#include "legged_nmpc/ocp/dynamics/measured_state.h"

namespace legged_nmpc {

WholeBodyController::WholeBodyController(const RobotModel& model, const LegFrames& legs,
                                         const WbcSettings& settings)
    : model_(model), settings_(settings), data_(model) {
  if (model.nj() != kNumJoints || model.numLegs() != kNumLegs) {
    throw std::invalid_argument(
        "WholeBodyController: the model has " + std::to_string(model.numLegs()) + " legs and " +
        std::to_string(model.nj()) + " joints, expected " + std::to_string(kNumLegs) + " and " +
        std::to_string(kNumJoints) + " (model " + model.source() + ")");
  }
  checkSize("legs.default_joint_positions", legs.default_joint_positions.size(), kNumJoints,
            "the standing posture of robot.yaml, 12 joints in leg order");
  validateWbcSettings(settings);
  q_default_ = legs.default_joint_positions;
  for (int j = 0; j < kNumJoints; ++j) {
    tau_limit_(j) = settings.torque_limit ? *settings.torque_limit
                                          : model.jointEffortLimit()(j);
    if (!(tau_limit_(j) > 0.0)) {
      throw std::invalid_argument("WholeBodyController: joint " + model.jointNames()[j] +
                                  " has no positive effort limit in " + model.source() +
                                  "; set torque_limit in the WBC settings");
    }
  }
  q_ws_ = Eigen::VectorXd::Zero(model.nq());
  v_ws_ = Eigen::VectorXd::Zero(model.nv());
  reset();
}

void WholeBodyController::reset() {
  info_ = WbcInfo{};
  safe_active_ = false;
  weights_initialized_ = false;
  has_last_time_ = false;
  last_tau_.setZero();
  safe_alpha_ = 0.0;
  for (double& w : weight_) w = 0.0;
}

const StateVector& WholeBodyController::measuredState(const Eigen::VectorXd& q,
                                                      const Eigen::VectorXd& v) {
  checkArguments(q, v);
  computeMeasuredState(q, v);
  return s_meas_;
}

void WholeBodyController::checkArguments(const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& v) const {
  checkSize("q", q.size(), model_.nq(),
            "q = [p_WB (3), theta_WB ZYX (3), q_j (12, leg order)], 18 entries");
  checkSize("v", v.size(), model_.nv(),
            "v = [v_WB world (3), omega_WB world (3), v_j (12)], 18 entries");
}

void WholeBodyController::computeMeasuredState(const Eigen::VectorXd& q,
                                               const Eigen::VectorXd& v) {
  measuredCentroidalState(model_, data_, q, v, &s_meas_);
}

// kOk, or why the policy cannot be used at t.
WbcStatus WholeBodyController::checkPolicy(const Policy& policy, double t) const {
  const int n = policy.horizon();
  if (!policy.valid || n < 1 || policy.times.size() != static_cast<std::size_t>(n) + 1 ||
      policy.states.size() != static_cast<std::size_t>(n) + 1 ||
      policy.gains.size() != static_cast<std::size_t>(n) ||
      policy.contacts.size() != static_cast<std::size_t>(n)) {
    return WbcStatus::kPolicyInvalid;
  }
  const double t0 = policy.startTime(), tN = policy.endTime();
  if (!std::isfinite(t0) || !std::isfinite(tN) || !(tN > t0)) return WbcStatus::kPolicyInvalid;
  if (t < t0 - settings_.policy_validity || t > tN + settings_.policy_validity ||
      t - t0 > settings_.max_policy_age) {
    return WbcStatus::kPolicyStale;
  }
  return WbcStatus::kOk;
}

// b_j (joint rows of b(q, v)) into b_j_ and the leg Jacobians into data_.J_leg.
void WholeBodyController::computeLegDynamics(const Eigen::VectorXd& q,
                                             const Eigen::VectorXd& v) {
  footJacobians(model_, data_, q);
  if (settings_.leg_dynamics_feedforward) {
    b_j_ = nonLinearEffects(model_, data_, q, v).tail<kNumJoints>();
  } else {
    b_j_.setZero();
  }
}

// The tracking law (file comment, items 1–6) into tau_raw_. False if the sample is not finite.
bool WholeBodyController::trackPolicy(const Policy& policy, double t, const Eigen::VectorXd& q,
                                      const Eigen::VectorXd& v, const ContactFlags* measured,
                                      double dt) {
  policy.evaluate(t, &info_.sample);
  const PolicySample& sample = info_.sample;
  if (!sample.x.allFinite() || !sample.u.allFinite()) return false;
  info_.u = sample.u;
  if (settings_.use_feedback_gains) {
    if (sample.K == nullptr || !sample.K->allFinite()) return false;
    computeMeasuredState(q, v);
    info_.s_measured = s_meas_;
    ds_ = s_meas_ - sample.x;
    for (int k = 0; k < 3; ++k) {
      double& e = ds_(state_index::kBaseOrientation + k);
      e = std::remainder(e, 2.0 * M_PI);  // the same attitude, the short way round
    }
    info_.u.noalias() += (*sample.K) * ds_;
    // The gains are a linearization: far from the plan they can ask the ground to pull. A
    // contact force is unilateral, so a foot whose corrected normal force is negative gets
    // none (the plan's own forces are non-negative through the OCP's barrier).
    for (int leg = 0; leg < kNumLegs; ++leg) {
      auto f = info_.u.segment<3>(input_index::contactForce(leg));
      if (f.z() < 0.0) f.setZero();
    }
  }
  computeLegDynamics(q, v);
  const bool accel_ff =
      settings_.swing_acceleration_feedforward && sample.contacts.numSwing() > 0;
  if (accel_ff) {
    plannedJointAcceleration(policy, sample.interval);
    crba(model_, data_, q);
  }
  info_.planned_contacts = sample.contacts;
  const bool use_measured = measured != nullptr && settings_.use_measured_contacts;
  ContactFlags effective = sample.contacts;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (use_measured && !measured->inContact(leg)) effective.setContact(leg, false);
  }
  info_.effective_contacts = effective;
  const double step = settings_.transition_time > 0.0 && dt >= 0.0
                          ? dt / settings_.transition_time
                          : 1.0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double target = effective.inContact(leg) ? 1.0 : 0.0;
    double& w = weight_[leg];
    w = weights_initialized_ ? w + std::clamp(target - w, -step, step) : target;
    info_.stance_weight[leg] = w;
    const int j0 = kJointsPerLeg * leg;
    const Eigen::Vector3d f_W = info_.u.segment<3>(input_index::contactForce(leg));
    const Eigen::Vector3d q_plan = sample.x.segment<3>(state_index::jointPositions(leg));
    const Eigen::Vector3d v_plan = info_.u.segment<3>(input_index::jointVelocities(leg));
    const Eigen::Vector3d kp = w * settings_.stance.kp + (1.0 - w) * settings_.swing.kp;
    const Eigen::Vector3d kd = w * settings_.stance.kd + (1.0 - w) * settings_.swing.kd;
    // docs/method_notes.md note 8: f is the force ON the robot, so the joints must apply −J_legᵀ f.
    tau_raw_.segment<3>(j0) =
        b_j_.segment<3>(j0) - w * (legJacobian(data_, leg).transpose() * f_W) +
        kp.cwiseProduct(q_plan - q.segment<3>(6 + j0)) +
        kd.cwiseProduct(v_plan - v.segment<3>(6 + j0));
    if (accel_ff && w < 1.0) {
      tau_raw_.segment<3>(j0).noalias() +=
          (1.0 - w) * (data_.M.block<3, 3>(6 + j0, 6 + j0) * a_plan_.segment<3>(j0));
    }
  }
  weights_initialized_ = true;
  return tau_raw_.allFinite();
}

// Vertical forces f_support_ (4) on the feet in @p feet that hold m·g without moment about
// the CoM: the minimum-norm solution of Σ f_z = m g, Σ (p_i − c)_{x,y} f_z = 0, clipped at
// zero (a CoM outside the support cannot be held by pushing anyway). After footJacobians(q).
void WholeBodyController::staticSupportForces(const Eigen::VectorXd& q, ContactFlags feet) {
  const Eigen::Vector3d& p_com = centerOfMass(model_, data_, q);
  Eigen::Matrix<double, 3, kNumLegs> A = Eigen::Matrix<double, 3, kNumLegs>::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!feet.inContact(leg)) continue;
    const Eigen::Vector3d r = data_.p_WF[leg] - p_com;
    A.col(leg) << 1.0, r.y(), r.x();
  }
  // Regularized: with fewer than three feet the moment rows cannot all be met.
  const Eigen::Matrix3d AAt = A * A.transpose() + 1e-6 * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d b(model_.totalMass() * kGravity, 0.0, 0.0);
  f_support_ = (A.transpose() * (AAt.inverse() * b)).cwiseMax(0.0);  // 3x3: closed form
}

// Planned joint accelerations a_plan_ (12) around interval k: the policy's v_j is constant
// per interval, so difference the neighbouring intervals over the distance of their midpoints
// (one-sided at the ends; zero for a one-interval policy).
void WholeBodyController::plannedJointAcceleration(const Policy& policy, int k) {
  const int n = policy.horizon();
  const int k0 = std::max(k - 1, 0), k1 = std::min(k + 1, n - 1);
  if (k1 == k0) {
    a_plan_.setZero();
    return;
  }
  auto mid = [&policy](int i) {
    return 0.5 * (policy.times[static_cast<std::size_t>(i)] +
                  policy.times[static_cast<std::size_t>(i) + 1]);
  };
  const double dt = mid(k1) - mid(k0);
  a_plan_ = (policy.inputs[static_cast<std::size_t>(k1)].tail<kNumJoints>() -
             policy.inputs[static_cast<std::size_t>(k0)].tail<kNumJoints>()) /
            dt;
  if (!a_plan_.allFinite()) a_plan_.setZero();
}

// The safe-mode posture law (file comment) into tau_raw_; q, v must be finite.
void WholeBodyController::holdPosture(double t, const Eigen::VectorXd& q,
                                      const Eigen::VectorXd& v, const ContactFlags* measured) {
  if (!safe_active_) {
    safe_active_ = true;
    safe_enter_time_ = t;  // NaN if entered at a non-finite time: set at the first finite one
    q_hold_ = q.tail<kNumJoints>();
    safe_alpha_ = 0.0;
  }
  if (std::isfinite(t)) {
    // Entered at a non-finite time: the blend starts now (with 0 it would jump to the end).
    if (!std::isfinite(safe_enter_time_)) safe_enter_time_ = t;
    safe_alpha_ = settings_.safe_mode.blend_time > 0.0
                      ? std::clamp((t - safe_enter_time_) / settings_.safe_mode.blend_time,
                                   0.0, 1.0)
                      : 1.0;
  }
  computeLegDynamics(q, v);
  // Support only where a foot touches: pushing down an airborne foot while three others
  // carry an equal quarter each tips the robot towards the airborne one.
  const ContactFlags feet = measured != nullptr ? *measured : ContactFlags::stance();
  staticSupportForces(q, feet);
  info_.support_forces = f_support_;
  const JointPdGains& g = settings_.safe_mode.gains;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int j0 = kJointsPerLeg * leg;
    const Eigen::Vector3d q_ref =
        q_hold_.segment<3>(j0) +
        safe_alpha_ * (q_default_.segment<3>(j0) - q_hold_.segment<3>(j0));
    Eigen::Vector3d tau_leg = b_j_.segment<3>(j0) +
                              g.kp.cwiseProduct(q_ref - q.segment<3>(6 + j0)) -
                              g.kd.cwiseProduct(v.segment<3>(6 + j0));
    if (feet.inContact(leg)) {
      tau_leg -= legJacobian(data_, leg).transpose() * Eigen::Vector3d(0.0, 0.0, f_support_(leg));
    }
    tau_raw_.segment<3>(j0) = tau_leg;
    weight_[leg] = feet.inContact(leg) ? 1.0 : 0.0;
    info_.stance_weight[leg] = weight_[leg];
  }
  info_.effective_contacts = feet;
  weights_initialized_ = false;  // the tracking law restarts its ramps from its own targets
}

WbcStatus WholeBodyController::computeImpl(const Policy& policy, double t,
                                           const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                           const ContactFlags* measured, JointTorques* tau) {
  checkArguments(q, v);
  if (tau == nullptr) throw std::invalid_argument("WholeBodyController::compute: tau is null");
  ++info_.calls;
  double dt = -1.0;  // < 0: no usable previous call, ramps restart
  if (std::isfinite(t)) {
    if (has_last_time_ && t >= last_time_ && t - last_time_ <= kMaxRampStep) dt = t - last_time_;
    last_time_ = t;
    has_last_time_ = true;
  }

  WbcStatus status = WbcStatus::kOk;
  const bool joints_finite = q.tail<kNumJoints>().allFinite() && v.tail<kNumJoints>().allFinite();
  if (!std::isfinite(t) || !joints_finite || !q.head<6>().allFinite() ||
      !v.head<6>().allFinite()) {
    status = WbcStatus::kNonFiniteInput;
    if (joints_finite && q.head<6>().allFinite() && v.head<6>().allFinite()) {
      holdPosture(t, q, v, measured);  // only the time is not finite: the state is usable
    } else if (joints_finite) {
      // Level base at rest: the leg gravity is then only approximate, the PD does the rest.
      q_ws_.head<6>().setZero();
      q_ws_.tail<kNumJoints>() = q.tail<kNumJoints>();
      v_ws_.head<6>().setZero();
      v_ws_.tail<kNumJoints>() = v.tail<kNumJoints>();
      holdPosture(t, q_ws_, v_ws_, measured);
    } else {
      tau_raw_ = last_tau_;  // nothing measured to act on: hold the last finite command
    }
  } else {
    status = checkPolicy(policy, t);
    if (status == WbcStatus::kOk && !trackPolicy(policy, t, q, v, measured, dt)) {
      status = WbcStatus::kPolicyInvalid;
    }
    if (status == WbcStatus::kOk) {
      safe_active_ = false;
    } else {
      holdPosture(t, q, v, measured);
    }
  }
  if (!tau_raw_.allFinite()) tau_raw_ = last_tau_;  // defensive: never emit a NaN

  // Saturation at the effort limits.
  int saturated = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    const double limit = tau_limit_(j);
    if (std::abs(tau_raw_(j)) > limit) ++saturated;
    (*tau)(j) = std::clamp(tau_raw_(j), -limit, limit);
  }
  last_tau_ = *tau;
  info_.status = status;
  info_.tau_unsaturated = tau_raw_;
  info_.saturated_joints = saturated;
  info_.saturated_samples += saturated;
  if (isSafeMode(status)) ++info_.safe_mode_calls;
  return status;
}

}  // namespace legged_nmpc
