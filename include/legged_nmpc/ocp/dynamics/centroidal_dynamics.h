#pragma once
/// @file centroidal_dynamics.h
/// The centroidal dynamics ṡ = f(s, u) of the optimal control problem (paper §2.1, eqs. 3–5;
/// README.md "Conventions") with exact, analytic Jacobians ∂f/∂s and ∂f/∂u, plus the foot kinematics that
/// the equality constraints (paper eq. 8) need: foot positions, foot velocities and their
/// Jacobians w.r.t. s and u.
///
/// State/input layout: ocp/dynamics/state_input_layout.h. With h = m [s_v; s_L] (s_v = v_com,
/// s_L = L_com/m) and f_i the contact forces (world, on the robot):
///
///   ṡ_v = Σ f_i / m + g                                               (eq. 3, linear)
///   ṡ_L = Σ (p_WF_i − p_WC) × f_i / m                                 (eq. 3, angular)
///   [v_WB; ω_WB] = A_b⁻¹ (h − A_j v_j)                                (eq. 4)
///   ṗ_WB = v_WB,  θ̇ = E_W(θ)⁻¹ ω_WB,  q̇_j = v_j.
///
/// How it is evaluated (the structure that makes it cheap). In the base frame B, with O the
/// base origin, all mass properties depend on q_j only: the CoM p_BC = c(q_j), the composite
/// inertia about the CoM I_G(q_j), and the momentum of the joint motion, linear P = Σ A_lin,l v_l
/// and angular about the CoM L_j = Σ A_ang,l v_l − c × P (leg_chain.h gives the per-leg parts
/// with their 3-wide derivatives). The world-frame centroidal momentum matrix is just this
/// rotated by R_WB, so inverting A_b is closed form:
///   ω_B = I_G⁻¹ (m R_WBᵀ s_L − L_j),   v_WB = s_v − R_WB (ω_B × c + P / m),
///   θ̇ = E_B(θ)⁻¹ ω_B (euler_zyx_derivatives.h),   ω_WB = R_WB ω_B,
///   p_WF_i − p_WC = R_WB (p_BF_i(q_i) − c).
/// The Jacobians follow by the chain rule with ∂(R x)/∂θ = −[R x]× E_W; nothing is
/// differentiated numerically or by AD.
///
/// Model kinds:
///  * kFullCentroidal: c, I_G and the joint-momentum term A_j v_j from the actual q_j.
///  * kSingleRigidBody (SRBD, as OCS2's CentroidalModelType::SingleRigidBodyDynamics): the robot's
///    mass distribution is frozen at the nominal joint configuration q_j⁰: c ≡ c(q_j⁰) and
///    I_G ≡ I_G(q_j⁰) (base frame, computed once in the constructor), and A_j ≡ 0, i.e. the
///    momentum the legs' own motion carries is neglected (ω_B = I_G⁰⁻¹ m R_WBᵀ s_L,
///    v_WB = s_v − R_WB (ω_B × c⁰)). The CoM is p_WC = p_WB + R_WB c⁰. The moment arms of the
///    contact forces still use the actual feet p_WF_i(q) from the leg kinematics. What it
///    approximates: that the legs (26 of ANYmal C's 52 kg, HAA links included) do not move the
///    CoM within the base, do not change the rotational inertia, and that swinging a leg does
///    not rotate or push the base. At q_j = q_j⁰ with v_j = 0 both kinds give the same f (the frozen values
///    are then the actual ones and A_j v_j = 0); their Jacobians differ.
///
/// Sparsity that callers may rely on (tested): rows 0–2 of ∂f/∂s are zero (ṡ_v depends on the
/// forces only) and rows 12–23 are zero (q̇_j = v_j); ∂f/∂u rows 0–2 are I/m on the forces,
/// rows 12–23 are [0 I]. No entry depends on p_WB (columns 6–8 of ∂f/∂s are zero).
///
/// Lifecycle: construct (the only allocation: copying the parameters) → evaluate with flowMap /
/// linearize and the kinematics accessors, which allocate nothing. One instance per thread: the
/// object owns its workspace. Results of the last (s, u) are cached, so asking for foot-velocity
/// Jacobians right after linearize(s, u) at the same point costs ~0.2 µs per foot instead of a
/// new linearization; a different (s, u) recomputes (the comparison is exact, element by
/// element). Cost (bench/centroidal_bench.cpp, this 2-core machine, median): f 0.5 µs (SRBD) /
/// 0.8 µs (full); f + both Jacobians 1.3 µs / 2.6 µs.

#include <Eigen/Core>
#include <array>

#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/spatial.h"
#include "legged_nmpc/ocp/dynamics/centroidal_model_kind.h"
#include "legged_nmpc/model/euler_zyx_derivatives.h"
#include "legged_nmpc/ocp/dynamics/leg_chain.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc {

class RobotModel;

/// The robot's mass properties and leg kinematics in the form CentroidalDynamics evaluates them.
struct CentroidalModelParameters {
  Inertia base;                          ///< base body with its fixed links, base frame
  std::array<LegChain, kNumLegs> legs;   ///< LF, RF, LH, RH
  Eigen::Matrix<double, kNumJoints, 1> q_joints_nominal =
      Eigen::Matrix<double, kNumJoints, 1>::Zero();  ///< q_j⁰ (12), where SRBD freezes I_G, c
};

/// Extracts CentroidalModelParameters from @p model (4 legs of 3 revolute joints, each leg a
/// chain base → HAA → HFE → KFE carrying the foot). Throws std::invalid_argument naming
/// model.source() if the model does not have that structure, or if @p q_joints_nominal does not
/// have 12 entries.
CentroidalModelParameters centroidalModelParameters(
    const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q_joints_nominal);

/// f(s, u), ∂f/∂s, ∂f/∂u and the foot kinematics of the centroidal model (file comment).
class CentroidalDynamics {
 public:
  /// Gravity, world frame (m/s²).
  static Eigen::Vector3d gravity() { return {0.0, 0.0, -9.81}; }

  /// From the robot model; SRBD freezes the mass properties at legs.default_joint_positions.
  CentroidalDynamics(const RobotModel& model, const LegFrames& legs, CentroidalModelKind kind);

  /// From already extracted parameters (tests build toy robots this way).
  CentroidalDynamics(const CentroidalModelParameters& params, CentroidalModelKind kind);

  /// A constant external force on the robot at its CoM (world frame, N; zero by default):
  /// ṡ_v = (Σ f_i + f_ext) / m + g. It models what the contact forces do not explain (a
  /// payload, a steady push) and is estimated by the MPC (mpc.h). No torque about the CoM, and
  /// no Jacobian changes (it is constant in s and u).
  void setExternalForce(const Eigen::Vector3d& f_ext) {
    if (f_ext != f_ext_) cached_level_ = kNone;  // the cached f is no longer valid
    f_ext_ = f_ext;
  }
  const Eigen::Vector3d& externalForce() const { return f_ext_; }

  /// The model kind this instance evaluates.
  CentroidalModelKind kind() const { return kind_; }
  /// Total mass m (kg).
  double mass() const { return mass_; }
  /// The parameters it was built from.
  const CentroidalModelParameters& parameters() const { return params_; }
  /// CoM in the base frame at the nominal joints, c⁰ = p_BC(q_j⁰) (3, m).
  const Eigen::Vector3d& comNominalInBase() const { return com_nominal_B_; }
  /// Composite inertia about the CoM at the nominal joints, base axes, I_G(q_j⁰) (3×3, kg m²).
  const Eigen::Matrix3d& inertiaNominalInBase() const { return inertia_nominal_B_; }

  /// ṡ = f(s, u) (24). @p s, @p u: 24 each (std::invalid_argument otherwise). The reference is
  /// valid until the next call on this object.
  const StateVector& flowMap(const Eigen::Ref<const Eigen::VectorXd>& s,
                             const Eigen::Ref<const Eigen::VectorXd>& u);

  /// f(s, u) (24) and its exact Jacobians ∂f/∂s (24×24) and ∂f/∂u (24×24), written into the
  /// caller's storage (fixed-size or pre-sized dynamic; std::invalid_argument on wrong sizes).
  void linearize(const Eigen::Ref<const Eigen::VectorXd>& s,
                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> f,
                 Eigen::Ref<Eigen::MatrixXd> dfds, Eigen::Ref<Eigen::MatrixXd> dfdu);

  /// Rows of ∂f/∂s and ∂f/∂u that depend on (s, u): 3..11 (L/m, p_WB, θ). The others are
  /// constant: zero in ∂f/∂s (d/dt v_com = Σf/m + g, d/dt q_j = v_j), 1/m on the forces (v_com
  /// rows) and the identity on v_j (q_j rows) in ∂f/∂u.
  static constexpr int kVaryingRowBegin = state_index::kAngularMomentum;
  static constexpr int kVaryingRowCount =
      state_index::kJointPositions - state_index::kAngularMomentum;

  /// linearize() for a caller that passes the same Jacobian buffers again and again (an
  /// integrator's): writes f and only the varying rows of @p dfds and @p dfdu. Their other rows
  /// must already hold the constants linearize() writes there (an earlier linearize() into the
  /// same storage by this object, or by one with the same mass, that nothing has overwritten
  /// since); the caller keeps track of that (CentroidalRk4Adapter). Saves zeroing and refilling
  /// 2 × 24 × 24 entries per call.
  void linearizeVaryingRows(const Eigen::Ref<const Eigen::VectorXd>& s,
                            const Eigen::Ref<const Eigen::VectorXd>& u,
                            Eigen::Ref<Eigen::VectorXd> f, Eigen::Ref<Eigen::MatrixXd> dfds,
                            Eigen::Ref<Eigen::MatrixXd> dfdu);

  /// Base twist [v_WB; ω_WB] (6, world frame, v_WB of the base origin) = A_b⁻¹ (h − A_j v_j),
  /// in the model's v coordinates.
  Eigen::Matrix<double, 6, 1> baseTwist(const Eigen::Ref<const Eigen::VectorXd>& s,
                                        const Eigen::Ref<const Eigen::VectorXd>& u);

  /// CoM position p_WC (3, m): p_WB + R_WB c(q_j), with c ≡ c⁰ for SRBD.
  Eigen::Vector3d comPosition(const Eigen::Ref<const Eigen::VectorXd>& s);

  /// Foot position p_WF of @p leg (0..3) (3, m), from the leg kinematics (both kinds).
  Eigen::Vector3d footPosition(const Eigen::Ref<const Eigen::VectorXd>& s, int leg);

  /// ∂p_WF/∂s of @p leg (3×24): identity on p_WB, −[R p_BF]× E_W on θ, R_WB J_BF on the leg's
  /// joints, zero elsewhere.
  void footPositionJacobian(const Eigen::Ref<const Eigen::VectorXd>& s, int leg,
                            Eigen::Ref<Eigen::MatrixXd> dp_ds);

  /// footPosition(s, leg) and footPositionJacobian(s, leg) through the (s, u) cache: no leg
  /// kinematics of their own when (s, u) is the last point evaluated (e.g. right after
  /// footVelocity() or linearize() there), which is how the swing constraints use them.
  Eigen::Vector3d footPosition(const Eigen::Ref<const Eigen::VectorXd>& s,
                               const Eigen::Ref<const Eigen::VectorXd>& u, int leg);
  void footPositionJacobian(const Eigen::Ref<const Eigen::VectorXd>& s,
                            const Eigen::Ref<const Eigen::VectorXd>& u, int leg,
                            Eigen::Ref<Eigen::MatrixXd> dp_ds);

  /// Foot velocity v_WF of @p leg (3, m/s, world) = J_WF(q) [v_WB; ω_WB; v_j] with the base
  /// twist of baseTwist(s, u): v_WB + R_WB (ω_B × p_BF + J_BF v_leg).
  Eigen::Vector3d footVelocity(const Eigen::Ref<const Eigen::VectorXd>& s,
                               const Eigen::Ref<const Eigen::VectorXd>& u, int leg);

  /// v_WF of @p leg (3) and its Jacobians ∂v_WF/∂s (3×24), ∂v_WF/∂u (3×24). Through the base
  /// twist, every foot velocity depends on the momentum, the orientation, all joints (full
  /// model) and all joint velocities (full model). Cheap right after linearize(s, u).
  void footVelocityLinearization(const Eigen::Ref<const Eigen::VectorXd>& s,
                                 const Eigen::Ref<const Eigen::VectorXd>& u, int leg,
                                 Eigen::Ref<Eigen::VectorXd> v_WF,
                                 Eigen::Ref<Eigen::MatrixXd> dv_ds,
                                 Eigen::Ref<Eigen::MatrixXd> dv_du);

  /// Forgets the cached evaluation point (the next call recomputes).
  void reset() { cached_level_ = kNone; }

 private:
  enum Level { kNone = 0, kValue = 1, kDerivatives = 2 };

  // The implementation (src/ocp/centroidal_dynamics.cpp) says what each of these does.
  static void writeFootPositionJacobian(const Eigen::Matrix3d& R, const Eigen::Matrix3d& E_W,
                                        const LegChainData& d, int leg,
                                        Eigen::Ref<Eigen::MatrixXd>& dp_ds);
  void writeVaryingRows(Eigen::Ref<Eigen::MatrixXd>& dfds,
                        Eigen::Ref<Eigen::MatrixXd>& dfdu) const;
  static void checkLeg(int leg);
  void massProperties(const std::array<LegChainData, kNumLegs>& legs, Eigen::Vector3d* c,
                      Eigen::Matrix3d* I_G) const;
  void update(const Eigen::Ref<const Eigen::VectorXd>& s,
              const Eigen::Ref<const Eigen::VectorXd>& u, Level level);
  void computeDerivatives();
  void computeValue();
  template <bool kFull>
  void computeDerivativesImpl();  // instantiated for both kinds in the .cpp only
  template <bool kFull>
  void footVelocityLinearizationImpl(int leg);  // likewise
  Eigen::Vector3d footVelocityValue(int leg) const;

  // --- parameters ---
  CentroidalModelParameters params_;
  CentroidalModelKind kind_;
  double mass_ = 0.0;
  Eigen::Vector3d f_ext_ = Eigen::Vector3d::Zero();  // setExternalForce()
  Eigen::Vector3d base_first_moment_;      // m_base c_base (base frame)
  Eigen::Matrix3d base_inertia_origin_;    // base body's rotational inertia about O
  Eigen::Vector3d com_nominal_B_;          // c⁰
  Eigen::Matrix3d inertia_nominal_B_;      // I_G(q_j⁰)
  Eigen::Matrix3d inertia_nominal_inv_B_;  // its inverse

  // --- cache of the last evaluation point ---
  Level cached_level_ = kNone;
  StateVector s_ = StateVector::Zero();
  InputVector u_ = InputVector::Zero();

  // --- workspace: values ---
  std::array<LegChainData, kNumLegs> legs_;
  std::array<LegChainData, kNumLegs> scratch_;  // for the s-only accessors (keeps the cache)
  Eigen::Vector3d c_, P_, L_j_, omega_B_, w_, v_WB_, theta_, force_sum_;
  Eigen::Matrix3d I_G_, I_G_inv_, R_WB_, E_W_, E_B_inv_;
  EulerZyxMaps euler_;
  std::array<Eigen::Vector3d, kNumLegs> d_W_;  // p_WF_i − p_WC
  StateVector f_ = StateVector::Zero();

  // --- workspace: derivatives (3×24 blocks of the rows that are not constant). Columns that
  // a model kind never writes stay at these zeros. ---
  Matrix3xState dsL_ds_ = Matrix3xState::Zero(), domegaB_ds_ = Matrix3xState::Zero(),
                dw_ds_ = Matrix3xState::Zero(), dvWB_ds_ = Matrix3xState::Zero(),
                dthetadot_ds_ = Matrix3xState::Zero();
  Matrix3xInput dsL_du_ = Matrix3xInput::Zero(), domegaB_du_ = Matrix3xInput::Zero(),
                dw_du_ = Matrix3xInput::Zero(), dvWB_du_ = Matrix3xInput::Zero(),
                dthetadot_du_ = Matrix3xInput::Zero();
  Eigen::Vector3d foot_v_WF_ = Eigen::Vector3d::Zero();  // footVelocityLinearization results
  Matrix3xState foot_dv_ds_ = Matrix3xState::Zero();
  Matrix3xInput foot_dv_du_ = Matrix3xInput::Zero();
};

}  // namespace legged_nmpc
