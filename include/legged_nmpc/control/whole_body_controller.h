#pragma once
/// @file whole_body_controller.h
/// The whole-body controller (docs/architecture.md, paper §2.5): turns the MPC's Policy into the 12
/// joint torques, at the simulator/robot rate (1 kHz). Coordinates as in README.md "Conventions":
/// q = [p_WB, θ_WB ZYX, q_j] (18), v = [v_WB world, ω_WB world, v_j] (18).
///
/// ## Control law
/// The paper's law is, per leg i, eq. (11) in stance and eq. (12) in swing:
///     stance: τ_i = J_iᵀ Rᵀ f_i,      swing: τ_i = K_p (q*_i − q_i) + K_d (v*_i − v_i).
/// What this controller computes instead, and why:
///  1. Sign and frame (docs/method_notes.md note 8). f_i is the force of the ground ON the robot, in world
///     coordinates, and J_leg,i the foot's translational Jacobian w.r.t. the leg's joints, also
///     in world coordinates (so no R). The joint rows of the floating-base dynamics
///     M v̇ + b = Sᵀτ + Σ J_iᵀ f_i give τ = −J_leg,iᵀ f_i for the force alone: the minus sign
///     is checked in MuJoCo by the tests (a squeeze of the feet comes out as a squeeze).
///  2. Leg dynamics. Both stance and swing legs get the joint rows of b(q, v) (RNEA at the
///     measured state: gravity, Coriolis and centrifugal forces of the legs, including those
///     caused by the base motion). With v̇ = 0 this is exactly the joint rows of the full
///     inverse dynamics τ = [M v̇ + b − Σ J_iᵀ f_i]_joints, i.e. the per-leg form is not an
///     approximation of the full one except for the acceleration term M_j· v̇. Of that term only
///     the swing legs' own part M_leg a*_j is kept (settings.swing_acceleration_feedforward):
///     a trot swing accelerates the HFE by ~80 rad/s² against M_HFE ≈ 0.28 kg m², ~20 N·m.
///     a*_j is the central difference of the policy's v_j, which the policy holds piecewise
///     constant (zero-order hold, policy.h). The base-acceleration part M_jb v̇_b is a few N·m
///     (≈ 2.3 N·m at the HFE for 5 m/s² vertically, CRBA at the standing pose) and on stance legs
///     it largely cancels against their own joint accelerations; it is left out.
///  3. Stance PD. A low-gain PD on the planned joints (settings.stance) is added on stance
///     legs. With the feet on the ground the leg PDs act as a spring-damper on the base pose:
///     the only regulation of the base when the MPC feedback gains are off, and the only
///     damping of the closed kinematic chains (MuJoCo models no joint damping). Without it
///     nothing but the plan's forces holds the base, and any error in them (CoM offset, contact
///     model) integrates into base motion. It is soft on purpose (it must not fight the plan):
///     on three feet it cannot stop the robot tipping like an inverted pendulum; there the
///     MPC's replanning or its feedback gains must act (the MuJoCo test with a hand-made
///     three-legged plan tips without gains and holds 1 mm with them).
///  4. Feedback gains (optional, settings.use_feedback_gains): u = u* + K (s_meas − s*) with the
///     measured centroidal state s_meas = [h/m from A(q) v, p_WB, θ_WB, q_j] (the OCP's state,
///     state_input_layout.h; angle errors wrapped to (−π, π]). Both the forces and the planned
///     joint velocities then come from u. A corrected force with a negative normal component is
///     set to zero (the ground cannot pull; the linear gains far from the plan would ask it to).
///  5. Contact mismatch. Late touchdown (planned stance, no measured contact): by default the
///     planned force is applied anyway; on a foot in the air −J_legᵀ f drives the foot down
///     onto the ground, which it reaches in a few ms, and then is the planned force. With
///     settings.use_measured_contacts (and measured contacts given) the foot gets the swing
///     law on the planned joints instead, which avoids that stomp but hovers if the base is
///     higher than planned (the closed loop found this; see wbc_settings.h). Early touchdown
///     (planned swing, measured contact) keeps the swing law: the planned force is zero anyway
///     (OCP swing constraint) and the plan's swing reaches the ground soon.
///  6. Transitions. Each leg has a stance weight w ∈ [0, 1] that ramps linearly over
///     settings.transition_time towards 1 (effective stance) or 0 (swing); the torque is
///     τ_i = b_i − w J_leg,iᵀ f_i + K_p(w) (q*_i − q_i) + K_d(w) (v*_i − v_i) with the gains
///     interpolated between the stance and swing gains. At touchdown the planned force fades in
///     (a real contact force also builds up over a few ms); at lift-off the plan's force is
///     already zero, and only the gains ramp.
///  7. Saturation at the URDF effort limit (or settings.torque_limit); saturated joints are
///     counted (info()).
///
/// ## Safe mode
/// When the policy is invalid (not filled, inconsistent sizes, non-finite numbers), stale
/// (t outside [t_0 − validity, t_N + validity] or t − t_0 > max_policy_age), or the measured
/// state is not finite, compute() returns a status other than kOk and holds a posture:
///     τ = b_j − Σ_{feet in contact} J_leg,iᵀ f_z,i e_z + K_p (q_ref − q_j) − K_d v_j,
/// q_ref moving linearly from the joints measured on entry to the default posture (robot.yaml)
/// in safe_mode.blend_time. Feet in contact: the measured ones if given, else all four. f_z,i
/// is the static support of the robot where it stands (Σ f_z = m g, no moment about the CoM,
/// minimum norm): m g / 4 each for a centred CoM, but the right split on three feet or with a
/// shifted CoM, where an equal split would tip the robot. With a non-finite base state but
/// finite joints the same law runs with a level base at rest (the leg gravity then is only
/// approximate); with non-finite joints the last finite torque is held.
///
/// compute() allocates nothing and never throws except for arguments of the wrong size (a
/// programming error, std::invalid_argument naming expected vs. got).

#include <Eigen/Core>
#include <array>

#include "legged_nmpc/control/wbc_settings.h"
#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/mpc/policy.h"
#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc {

struct LegFrames;  // by reference only (src/control/whole_body_controller.cpp includes it)

/// The 12 joint torques (N·m), leg order LF, RF, LH, RH × HAA, HFE, KFE.
using JointTorques = Eigen::Matrix<double, kNumJoints, 1>;

/// Outcome of WholeBodyController::compute(). Everything but kOk means safe mode.
enum class WbcStatus {
  kOk,               ///< the policy was tracked
  kPolicyStale,      ///< t is outside the policy's validity window: safe mode
  kPolicyInvalid,    ///< the policy is not valid / inconsistent / not finite: safe mode
  kNonFiniteInput,   ///< t, q or v has a NaN/inf entry: safe mode (see the file comment)
};

/// "ok", "policy_stale", "policy_invalid", "non_finite_input".
inline const char* to_string(WbcStatus status) {
  switch (status) {
    case WbcStatus::kOk: return "ok";
    case WbcStatus::kPolicyStale: return "policy_stale";
    case WbcStatus::kPolicyInvalid: return "policy_invalid";
    case WbcStatus::kNonFiniteInput: return "non_finite_input";
  }
  return "unknown";
}

/// True for every status in which the controller held a posture instead of the policy.
inline bool isSafeMode(WbcStatus status) { return status != WbcStatus::kOk; }

/// What the last compute() did (for logs, tests and the runner's metrics).
struct WbcInfo {
  WbcStatus status = WbcStatus::kOk;
  PolicySample sample;                 ///< policy sample of the last call that tracked it
  InputVector u = InputVector::Zero();  ///< input used: u* (+ K Δs with feedback gains)
  StateVector s_measured = StateVector::Zero();  ///< measured centroidal state (feedback only)
  std::array<double, kNumLegs> stance_weight{};  ///< per leg, w ∈ [0, 1] (1 = stance)
  ContactFlags planned_contacts;       ///< contact flags of the policy at t
  ContactFlags effective_contacts;     ///< planned and (if used) measured
  JointTorques tau_unsaturated = JointTorques::Zero();  ///< before saturation (N·m)
  /// Safe mode: vertical support force per foot (4, N) of the last safe-mode call.
  Eigen::Vector4d support_forces = Eigen::Vector4d::Zero();
  int saturated_joints = 0;            ///< joints saturated in the last call (0..12)
  long calls = 0;                      ///< compute() calls since construction / reset()
  long saturated_samples = 0;          ///< sum of saturated_joints over those calls
  long safe_mode_calls = 0;            ///< calls that returned a safe-mode status
  /// Fraction of joint samples that were saturated since construction / reset() (0 if none).
  double saturationFraction() const {
    return calls > 0 ? static_cast<double>(saturated_samples) / (kNumJoints * calls) : 0.0;
  }
};

/// Policy + measured state → joint torques (see the file comment for the law).
class WholeBodyController {
 public:
  using Vector12 = Eigen::Matrix<double, kNumJoints, 1>;

  /// Allocates every buffer. Throws std::invalid_argument if the model is not a 4-leg, 12-joint
  /// robot, if legs.default_joint_positions does not have 12 entries, or if the settings are out
  /// of range (validateWbcSettings).
  WholeBodyController(const RobotModel& model, const LegFrames& legs, const WbcSettings& settings);

  /// Torques @p tau (12) for the policy at time @p t (s) and the measured state @p q (18),
  /// @p v (18); contacts are taken from the plan. Allocation-free; throws
  /// std::invalid_argument only for wrong sizes or a null @p tau.
  WbcStatus compute(const Policy& policy, double t, const Eigen::VectorXd& q,
                    const Eigen::VectorXd& v, JointTorques* tau) {
    return computeImpl(policy, t, q, v, nullptr, tau);
  }
  /// As above, with the measured foot contacts (e.g. from contact sensors or the estimator),
  /// used for late touchdowns and for the safe mode's force feed-forward.
  WbcStatus compute(const Policy& policy, double t, const Eigen::VectorXd& q,
                    const Eigen::VectorXd& v, ContactFlags measured_contacts, JointTorques* tau) {
    return computeImpl(policy, t, q, v, &measured_contacts, tau);
  }

  /// Forgets the stance-weight ramps, the safe-mode posture, the held torque and the counters.
  void reset();

  const WbcInfo& info() const { return info_; }
  const WbcSettings& settings() const { return settings_; }
  /// Symmetric torque limits per joint (12, N·m).
  const Vector12& torqueLimits() const { return tau_limit_; }
  /// True while the safe mode holds a posture.
  bool inSafeMode() const { return safe_active_; }

  /// The OCP state s (24) measured at @p q (18), @p v (18): [h/m (6) with h = A(q) v,
  /// p_WB, θ_WB, q_j]. Allocation-free (uses the controller's workspace).
  const StateVector& measuredState(const Eigen::VectorXd& q, const Eigen::VectorXd& v);

 private:
  void checkArguments(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;
  void computeMeasuredState(const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  WbcStatus checkPolicy(const Policy& policy, double t) const;
  void computeLegDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  bool trackPolicy(const Policy& policy, double t, const Eigen::VectorXd& q,
                   const Eigen::VectorXd& v, const ContactFlags* measured, double dt);
  void staticSupportForces(const Eigen::VectorXd& q, ContactFlags feet);
  void plannedJointAcceleration(const Policy& policy, int k);
  void holdPosture(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                   const ContactFlags* measured);
  WbcStatus computeImpl(const Policy& policy, double t, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& v, const ContactFlags* measured,
                        JointTorques* tau);

  // A gap between two calls longer than this (s) restarts the stance-weight ramps.
  static constexpr double kMaxRampStep = 0.1;

  const RobotModel& model_;
  WbcSettings settings_;
  RobotData data_;
  Vector12 q_default_ = Vector12::Zero();
  Vector12 tau_limit_ = Vector12::Zero();

  WbcInfo info_;
  std::array<double, kNumLegs> weight_{};
  bool weights_initialized_ = false;
  bool has_last_time_ = false;
  double last_time_ = 0.0;
  bool safe_active_ = false;
  double safe_enter_time_ = 0.0;
  double safe_alpha_ = 0.0;
  Vector12 q_hold_ = Vector12::Zero();

  // Workspace.
  StateVector s_meas_ = StateVector::Zero();
  StateVector ds_ = StateVector::Zero();
  Vector12 b_j_ = Vector12::Zero();
  Vector12 a_plan_ = Vector12::Zero();
  Eigen::Vector4d f_support_ = Eigen::Vector4d::Zero();
  JointTorques tau_raw_ = JointTorques::Zero();
  JointTorques last_tau_ = JointTorques::Zero();
  Eigen::VectorXd q_ws_, v_ws_;
};

}  // namespace legged_nmpc
