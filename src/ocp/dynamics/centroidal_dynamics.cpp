// Compiled once in the core: CentroidalDynamics is not a template, and its evaluations (~1 µs
// each) are far larger than a call; only the few accessors stay inline in the header.
#include "legged_nmpc/ocp/dynamics/centroidal_dynamics.h"

#include <Eigen/Geometry>  // cross products
#include <stdexcept>
#include <string>

#include "legged_nmpc/common/check.h"
#include "legged_nmpc/model/euler_zyx.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/model/spatial.h"

namespace legged_nmpc {

CentroidalModelParameters centroidalModelParameters(
    const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q_joints_nominal) {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(model.source() + ": centroidal dynamics: " + what);
  };
  if (model.numLegs() != kNumLegs || model.nj() != kNumJoints) {
    fail("needs " + std::to_string(kNumLegs) + " legs and " + std::to_string(kNumJoints) +
         " joints, the model has " + std::to_string(model.numLegs()) + " legs and " +
         std::to_string(model.nj()) + " joints");
  }
  checkSize("q_joints_nominal", q_joints_nominal.size(), kNumJoints,
            "nominal joint positions, leg order LF RF LH RH x HAA HFE KFE");
  CentroidalModelParameters params;
  params.base = model.bodyInertia(0);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    LegChain& chain = params.legs[leg];
    for (int k = 0; k < kJointsPerLeg; ++k) {
      const int body = RobotModel::legJoint(leg, k) + 1;
      const int expected_parent = k == 0 ? 0 : body - 1;
      if (model.parent(body) != expected_parent) {
        fail("joint " + model.jointNames()[body - 1] + " is not attached to " +
             model.bodyName(expected_parent) + " (legs must be base-HAA-HFE-KFE chains)");
      }
      chain.R_PJ[k] = model.jointPlacement(body).R;
      chain.p_PJ[k] = model.jointPlacement(body).p;
      chain.axis_J[k] = model.jointAxis(body).normalized();
      chain.links[k] = model.bodyInertia(body);
    }
    if (model.footBody(leg) != RobotModel::legJoint(leg, kJointsPerLeg - 1) + 1) {
      fail("the foot of leg " + model.legNames()[leg] + " is not on its KFE body");
    }
    chain.p_LF = model.footPlacement(leg).p;
  }
  params.q_joints_nominal = q_joints_nominal;
  return params;
}

CentroidalDynamics::CentroidalDynamics(const RobotModel& model, const LegFrames& legs,
                                       CentroidalModelKind kind)
    : CentroidalDynamics(centroidalModelParameters(model, legs.default_joint_positions),
                         kind) {}

CentroidalDynamics::CentroidalDynamics(const CentroidalModelParameters& params,
                                       CentroidalModelKind kind)
    : params_(params), kind_(kind) {
  mass_ = params_.base.mass;
  for (const LegChain& leg : params_.legs) {
    for (const Inertia& link : leg.links) mass_ += link.mass;
  }
  if (!(mass_ > 0.0)) throw std::invalid_argument("centroidal dynamics: total mass must be > 0");
  base_first_moment_ = params_.base.mass * params_.base.com;
  const Eigen::Matrix3d C = skew(params_.base.com);
  base_inertia_origin_ = params_.base.I_c - params_.base.mass * C * C;
  // The frozen SRBD quantities: composite CoM and inertia about it at q_j⁰.
  std::array<LegChainData, kNumLegs> nominal;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    legChainKinematics(params_.legs[leg],
                       params_.q_joints_nominal.segment<3>(kJointsPerLeg * leg), &nominal[leg]);
    legChainComposites(params_.legs[leg], &nominal[leg]);
  }
  massProperties(nominal, &com_nominal_B_, &inertia_nominal_B_);
  inertia_nominal_inv_B_ = inertia_nominal_B_.inverse();
  reset();
}

const StateVector& CentroidalDynamics::flowMap(const Eigen::Ref<const Eigen::VectorXd>& s,
                                               const Eigen::Ref<const Eigen::VectorXd>& u) {
  update(s, u, kValue);
  return f_;
}

void CentroidalDynamics::linearize(const Eigen::Ref<const Eigen::VectorXd>& s,
                                   const Eigen::Ref<const Eigen::VectorXd>& u,
                                   Eigen::Ref<Eigen::VectorXd> f, Eigen::Ref<Eigen::MatrixXd> dfds,
                                   Eigen::Ref<Eigen::MatrixXd> dfdu) {
  linearizeVaryingRows(s, u, f, dfds, dfdu);
  // The constant rows, outside kVaryingRowBegin .. kVaryingRowBegin + kVaryingRowCount.
  constexpr int kEnd = kVaryingRowBegin + kVaryingRowCount;
  dfds.topRows(kVaryingRowBegin).setZero();
  dfds.bottomRows(kStateDim - kEnd).setZero();
  dfdu.topRows(kVaryingRowBegin).setZero();
  dfdu.bottomRows(kStateDim - kEnd).setZero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    dfdu.block<3, 3>(state_index::kComVelocity, input_index::contactForce(leg)).diagonal()
        .setConstant(1.0 / mass_);
  }
  dfdu.block<kNumJoints, kNumJoints>(state_index::kJointPositions,
                                     input_index::kJointVelocities)
      .setIdentity();
}

void CentroidalDynamics::linearizeVaryingRows(const Eigen::Ref<const Eigen::VectorXd>& s,
                                              const Eigen::Ref<const Eigen::VectorXd>& u,
                                              Eigen::Ref<Eigen::VectorXd> f,
                                              Eigen::Ref<Eigen::MatrixXd> dfds,
                                              Eigen::Ref<Eigen::MatrixXd> dfdu) {
  checkSize("f", f.size(), kStateDim);
  checkShape("dfds", dfds.rows(), dfds.cols(), kStateDim, kStateDim);
  checkShape("dfdu", dfdu.rows(), dfdu.cols(), kStateDim, kInputDim);
  update(s, u, kDerivatives);
  f = f_;
  writeVaryingRows(dfds, dfdu);
}

Eigen::Matrix<double, 6, 1> CentroidalDynamics::baseTwist(
    const Eigen::Ref<const Eigen::VectorXd>& s, const Eigen::Ref<const Eigen::VectorXd>& u) {
  update(s, u, kValue);
  Eigen::Matrix<double, 6, 1> twist;
  twist << v_WB_, R_WB_ * omega_B_;
  return twist;
}

Eigen::Vector3d CentroidalDynamics::comPosition(const Eigen::Ref<const Eigen::VectorXd>& s) {
  checkSize("s", s.size(), kStateDim, "s = [v_com, L_com/m, p_WB, theta ZYX, q_j] (24)");
  const Eigen::Vector3d theta = s.segment<3>(state_index::kBaseOrientation);
  const Eigen::Vector3d p_WB = s.segment<3>(state_index::kBasePosition);
  if (kind_ == CentroidalModelKind::kSingleRigidBody) {
    return p_WB + rotationMatrixZyx(theta) * com_nominal_B_;
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    legChainKinematics(params_.legs[leg], s.segment<3>(state_index::jointPositions(leg)),
                       &scratch_[leg]);
    legChainComposites(params_.legs[leg], &scratch_[leg]);
  }
  Eigen::Vector3d c;
  Eigen::Matrix3d I_G;
  massProperties(scratch_, &c, &I_G);
  return p_WB + rotationMatrixZyx(theta) * c;
}

Eigen::Vector3d CentroidalDynamics::footPosition(const Eigen::Ref<const Eigen::VectorXd>& s,
                                                 int leg) {
  checkSize("s", s.size(), kStateDim, "s = [v_com, L_com/m, p_WB, theta ZYX, q_j] (24)");
  checkLeg(leg);
  LegChainData& d = scratch_[0];
  legChainKinematics(params_.legs[leg], s.segment<3>(state_index::jointPositions(leg)), &d);
  return s.segment<3>(state_index::kBasePosition) +
         rotationMatrixZyx<double>(s.segment<3>(state_index::kBaseOrientation)) * d.p_BF;
}

void CentroidalDynamics::footPositionJacobian(const Eigen::Ref<const Eigen::VectorXd>& s, int leg,
                                              Eigen::Ref<Eigen::MatrixXd> dp_ds) {
  checkSize("s", s.size(), kStateDim, "s = [v_com, L_com/m, p_WB, theta ZYX, q_j] (24)");
  checkLeg(leg);
  checkShape("dp_ds", dp_ds.rows(), dp_ds.cols(), 3, kStateDim);
  const Eigen::Vector3d theta = s.segment<3>(state_index::kBaseOrientation);
  LegChainData& d = scratch_[0];
  legChainKinematics(params_.legs[leg], s.segment<3>(state_index::jointPositions(leg)), &d);
  writeFootPositionJacobian(rotationMatrixZyx(theta), angularVelocityMapWorldZyx(theta), d,
                            leg, dp_ds);
}

Eigen::Vector3d CentroidalDynamics::footPosition(const Eigen::Ref<const Eigen::VectorXd>& s,
                                                 const Eigen::Ref<const Eigen::VectorXd>& u,
                                                 int leg) {
  checkLeg(leg);
  update(s, u, kValue);
  return s_.segment<3>(state_index::kBasePosition) + R_WB_ * legs_[leg].p_BF;
}

void CentroidalDynamics::footPositionJacobian(const Eigen::Ref<const Eigen::VectorXd>& s,
                                              const Eigen::Ref<const Eigen::VectorXd>& u, int leg,
                                              Eigen::Ref<Eigen::MatrixXd> dp_ds) {
  checkLeg(leg);
  checkShape("dp_ds", dp_ds.rows(), dp_ds.cols(), 3, kStateDim);
  update(s, u, kValue);
  writeFootPositionJacobian(R_WB_, E_W_, legs_[leg], leg, dp_ds);
}

Eigen::Vector3d CentroidalDynamics::footVelocity(const Eigen::Ref<const Eigen::VectorXd>& s,
                                                 const Eigen::Ref<const Eigen::VectorXd>& u,
                                                 int leg) {
  checkLeg(leg);
  update(s, u, kValue);
  return footVelocityValue(leg);
}

void CentroidalDynamics::footVelocityLinearization(const Eigen::Ref<const Eigen::VectorXd>& s,
                                                   const Eigen::Ref<const Eigen::VectorXd>& u,
                                                   int leg, Eigen::Ref<Eigen::VectorXd> v_WF,
                                                   Eigen::Ref<Eigen::MatrixXd> dv_ds,
                                                   Eigen::Ref<Eigen::MatrixXd> dv_du) {
  checkLeg(leg);
  checkSize("v_WF", v_WF.size(), 3);
  checkShape("dv_ds", dv_ds.rows(), dv_ds.cols(), 3, kStateDim);
  checkShape("dv_du", dv_du.rows(), dv_du.cols(), 3, kInputDim);
  update(s, u, kDerivatives);
  if (kind_ == CentroidalModelKind::kFullCentroidal) {
    footVelocityLinearizationImpl<true>(leg);
  } else {
    footVelocityLinearizationImpl<false>(leg);
  }
  v_WF = foot_v_WF_;
  dv_ds = foot_dv_ds_;
  dv_du = foot_dv_du_;
}

// ∂p_WF/∂s of one leg from the base rotation R, the map E_W of θ and the leg's kinematics.
void CentroidalDynamics::writeFootPositionJacobian(const Eigen::Matrix3d& R,
                                                   const Eigen::Matrix3d& E_W,
                                                   const LegChainData& d, int leg,
                                                   Eigen::Ref<Eigen::MatrixXd>& dp_ds) {
  dp_ds.setZero();
  dp_ds.block<3, 3>(0, state_index::kBasePosition).setIdentity();
  dp_ds.block<3, 3>(0, state_index::kBaseOrientation) =
      rotatedVectorJacobianZyx(R * d.p_BF, E_W);
  dp_ds.block<3, 3>(0, state_index::jointPositions(leg)) = R * d.J_BF;
}

// Rows kVaryingRowBegin.. of ∂f/∂s and ∂f/∂u (after update(.., kDerivatives)).
void CentroidalDynamics::writeVaryingRows(Eigen::Ref<Eigen::MatrixXd>& dfds,
                                          Eigen::Ref<Eigen::MatrixXd>& dfdu) const {
  dfds.block<3, kStateDim>(state_index::kAngularMomentum, 0) = dsL_ds_;
  dfds.block<3, kStateDim>(state_index::kBasePosition, 0) = dvWB_ds_;
  dfds.block<3, kStateDim>(state_index::kBaseOrientation, 0) = dthetadot_ds_;
  dfdu.block<3, kInputDim>(state_index::kAngularMomentum, 0) = dsL_du_;
  dfdu.block<3, kInputDim>(state_index::kBasePosition, 0) = dvWB_du_;
  dfdu.block<3, kInputDim>(state_index::kBaseOrientation, 0) = dthetadot_du_;
}

void CentroidalDynamics::checkLeg(int leg) {
  if (leg < 0 || leg >= kNumLegs) {
    throw std::invalid_argument("leg index " + std::to_string(leg) +
                                " out of range, expected 0.." + std::to_string(kNumLegs - 1) +
                                " (LF, RF, LH, RH)");
  }
}

/// CoM c (base frame) and inertia about it I_G (base axes) from the legs' composites.
void CentroidalDynamics::massProperties(const std::array<LegChainData, kNumLegs>& legs,
                                        Eigen::Vector3d* c, Eigen::Matrix3d* I_G) const {
  Eigen::Vector3d M = base_first_moment_;
  Eigen::Matrix3d Theta = base_inertia_origin_;
  for (const LegChainData& d : legs) {
    M += d.first_moment_sub[0];
    Theta += d.inertia_sub[0];
  }
  *c = M / mass_;
  const Eigen::Matrix3d C = skew(*c);
  *I_G = Theta + mass_ * C * C;  // parallel axis: Θ_O = I_G − m [c]×²
}

void CentroidalDynamics::update(const Eigen::Ref<const Eigen::VectorXd>& s,
                                const Eigen::Ref<const Eigen::VectorXd>& u, Level level) {
  checkSize("s", s.size(), kStateDim, "s = [v_com, L_com/m, p_WB, theta ZYX, q_j] (24)");
  checkSize("u", u.size(), kInputDim, "u = [f_LF, f_RF, f_LH, f_RH (world), v_j] (24)");
  if (cached_level_ != kNone && s == s_ && u == u_) {
    if (cached_level_ >= level) return;
    computeDerivatives();
    cached_level_ = kDerivatives;
    return;
  }
  s_ = s;
  u_ = u;
  computeValue();
  cached_level_ = kValue;
  if (level == kDerivatives) {
    computeDerivatives();
    cached_level_ = kDerivatives;
  }
}

void CentroidalDynamics::computeDerivatives() {
  if (kind_ == CentroidalModelKind::kFullCentroidal) {
    computeDerivativesImpl<true>();
  } else {
    computeDerivativesImpl<false>();
  }
}

void CentroidalDynamics::computeValue() {
  const bool full = kind_ == CentroidalModelKind::kFullCentroidal;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    legChainKinematics(params_.legs[leg], s_.segment<3>(state_index::jointPositions(leg)),
                       &legs_[leg]);
    if (full) legChainComposites(params_.legs[leg], &legs_[leg]);
  }
  if (full) {
    massProperties(legs_, &c_, &I_G_);
    Eigen::Matrix<double, 6, 1> h_joints = Eigen::Matrix<double, 6, 1>::Zero();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      h_joints.noalias() +=
          legs_[leg].momentum_matrix * u_.segment<3>(input_index::jointVelocities(leg));
    }
    P_ = h_joints.tail<3>();
    L_j_ = h_joints.head<3>() - c_.cross(P_);  // about the CoM instead of O
    I_G_inv_ = I_G_.inverse();  // 3×3 closed form; I_G is positive definite
  } else {
    c_ = com_nominal_B_;
    I_G_ = inertia_nominal_B_;
    I_G_inv_ = inertia_nominal_inv_B_;
    P_.setZero();
    L_j_.setZero();
  }
  theta_ = s_.segment<3>(state_index::kBaseOrientation);
  euler_.compute(theta_);  // one sin/cos evaluation for R_WB, E_W, E_B⁻¹ and ∂θ̇/∂θ
  R_WB_ = euler_.R_WB();
  E_W_ = euler_.E_W();
  E_B_inv_ = euler_.E_B_inv();
  const Eigen::Vector3d s_v = s_.segment<3>(state_index::kComVelocity);
  const Eigen::Vector3d s_L = s_.segment<3>(state_index::kAngularMomentum);
  omega_B_.noalias() = I_G_inv_ * (mass_ * (R_WB_.transpose() * s_L) - L_j_);
  w_ = omega_B_.cross(c_) + P_ / mass_;
  v_WB_ = s_v - R_WB_ * w_;

  Eigen::Vector3d force_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_sum = Eigen::Vector3d::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Eigen::Vector3d f_i = u_.segment<3>(input_index::contactForce(leg));
    d_W_[leg] = R_WB_ * (legs_[leg].p_BF - c_);  // p_WF − p_WC
    force_sum += f_i;
    torque_sum += d_W_[leg].cross(f_i);
  }
  force_sum_ = force_sum;
  f_.segment<3>(state_index::kComVelocity) = (force_sum + f_ext_) / mass_ + gravity();
  f_.segment<3>(state_index::kAngularMomentum) = torque_sum / mass_;
  f_.segment<3>(state_index::kBasePosition) = v_WB_;
  f_.segment<3>(state_index::kBaseOrientation) = E_B_inv_ * omega_B_;
  f_.segment<kNumJoints>(state_index::kJointPositions) =
      u_.segment<kNumJoints>(input_index::kJointVelocities);
}

/// The Jacobians of the rows that are not constant. ω_B (and with it v_WB, θ̇) depends on s
/// through s_L, θ and — full model only — q_j, and on u only through v_j (full model only):
/// the products are restricted to those columns (kOmegaCols from s_L on).
template <bool kFull>
void CentroidalDynamics::computeDerivativesImpl() {
  constexpr int kL = state_index::kAngularMomentum;
  constexpr int kTh = state_index::kBaseOrientation;
  constexpr int kOmegaCols = kFull ? kStateDim - kL : kTh + 3 - kL;  // s_L .. q_j / s_L .. θ
  constexpr int kV = input_index::kJointVelocities;
  const double inv_m = 1.0 / mass_;
  const Eigen::Vector3d s_L = s_.segment<3>(kL);

  // --- ṡ_L = Σ d_i × f_i / m, d_i = R (p_BF_i − c) ---
  dsL_ds_.setZero();
  dsL_du_.setZero();
  Eigen::Matrix3d sum_fx_dx = Eigen::Matrix3d::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Eigen::Matrix3d Fx = skew(u_.segment<3>(input_index::contactForce(leg)));
    const Eigen::Matrix3d Dx = skew(d_W_[leg]);
    sum_fx_dx.noalias() += Fx * Dx;  // ∂(d × f)/∂θ = [f]× [d]× E_W
    // ∂/∂q_leg through p_BF: −[f]× R J_BF
    dsL_ds_.block<3, 3>(0, state_index::jointPositions(leg)).noalias() =
        -inv_m * (Fx * (R_WB_ * legs_[leg].J_BF));
    dsL_du_.block<3, 3>(0, input_index::contactForce(leg)) = inv_m * Dx;
  }
  dsL_ds_.block<3, 3>(0, kTh).noalias() = inv_m * (sum_fx_dx * E_W_);

  // --- ω_B = I_G⁻¹ (m Rᵀ s_L − L_j) and w = ω_B × c + P/m ---
  domegaB_ds_.setZero();
  dw_ds_.setZero();
  const Eigen::Matrix3d IinvRt = I_G_inv_ * R_WB_.transpose();
  domegaB_ds_.block<3, 3>(0, kL) = mass_ * IinvRt;
  domegaB_ds_.block<3, 3>(0, kTh).noalias() = mass_ * (IinvRt * (skew(s_L) * E_W_));
  if constexpr (kFull) {
    domegaB_du_.setZero();
    dw_du_.setZero();
    const Eigen::Matrix3d Cx = skew(c_);
    // ∂ṡ_L/∂q through c: −Σ (R ∂c) × f_i = [F]× R ∂c
    const Eigen::Matrix3d FxR = skew(force_sum_) * R_WB_;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegChainData& d = legs_[leg];
      const int qcol = state_index::jointPositions(leg);
      const int vcol = input_index::jointVelocities(leg);
      const Eigen::Vector3d v_leg = u_.segment<3>(vcol);
      const Eigen::Matrix3d A_lin = d.momentum_matrix.bottomRows<3>();
      const Eigen::Matrix3d dc = inv_m * A_lin;  // ∂c/∂q_leg
      dsL_ds_.block<3, 3>(0, qcol).noalias() += FxR * (inv_m * dc);
      const Eigen::Matrix<double, 6, 3> dh = legChainMomentumDerivative(d, v_leg);
      Eigen::Matrix3d rhs;  // ∂(I_G ω_B + L_j)/∂q at fixed ω_B, one column per joint
      const Eigen::Vector3d c_x_w = c_.cross(omega_B_);
      for (int k = 0; k < kJointsPerLeg; ++k) {
        const Eigen::Vector3d dck = dc.col(k);
        // ∂I_G = ∂Θ + m ([∂c]× [c]× + [c]× [∂c]×), applied to ω_B
        const Eigen::Vector3d dIw = legChainInertiaDerivative(d, k) * omega_B_ +
                                    mass_ * (dck.cross(c_x_w) + c_.cross(dck.cross(omega_B_)));
        const Eigen::Vector3d dP = dh.block<3, 1>(3, k);
        const Eigen::Vector3d dLj = dh.block<3, 1>(0, k) - dck.cross(P_) - c_.cross(dP);
        rhs.col(k) = dIw + dLj;
        dw_ds_.col(qcol + k) = omega_B_.cross(dck) + inv_m * dP;  // the ∂ω_B × c part below
      }
      domegaB_ds_.block<3, 3>(0, qcol).noalias() = -I_G_inv_ * rhs;
      // ∂L_j/∂v_leg = A_ang − [c]× A_lin ; ∂P/∂v_leg = A_lin
      const Eigen::Matrix3d dLj_dv = d.momentum_matrix.topRows<3>() - Cx * A_lin;
      domegaB_du_.block<3, 3>(0, vcol).noalias() = -I_G_inv_ * dLj_dv;
      dw_du_.block<3, 3>(0, vcol) = inv_m * A_lin;
    }
  }
  // w = ω_B × c + P/m: add the ω_B part, −[c]× ∂ω_B.
  const Eigen::Matrix3d Cx = skew(c_);
  dw_ds_.middleCols<kOmegaCols>(kL).noalias() -= Cx * domegaB_ds_.middleCols<kOmegaCols>(kL);

  // --- v_WB = s_v − R w ---
  dvWB_ds_.setZero();
  dvWB_ds_.middleCols<kOmegaCols>(kL).noalias() = -R_WB_ * dw_ds_.middleCols<kOmegaCols>(kL);
  dvWB_ds_.block<3, 3>(0, state_index::kComVelocity).setIdentity();
  dvWB_ds_.block<3, 3>(0, kTh) -= rotatedVectorJacobianZyx(R_WB_ * w_, E_W_);

  // --- θ̇ = E_B⁻¹ ω_B ---
  dthetadot_ds_.setZero();
  dthetadot_ds_.middleCols<kOmegaCols>(kL).noalias() =
      E_B_inv_ * domegaB_ds_.middleCols<kOmegaCols>(kL);
  dthetadot_ds_.block<3, 3>(0, kTh) += euler_.ratesJacobian(omega_B_);

  if constexpr (kFull) {
    dw_du_.rightCols<kNumJoints>().noalias() -= Cx * domegaB_du_.rightCols<kNumJoints>();
    dvWB_du_.rightCols<kNumJoints>().noalias() = -R_WB_ * dw_du_.rightCols<kNumJoints>();
    dthetadot_du_.rightCols<kNumJoints>().noalias() =
        E_B_inv_ * domegaB_du_.rightCols<kNumJoints>();
  }
  static_assert(kV + kNumJoints == kInputDim, "v_j must be the last block of u");
}

/// v_WF = v_WB + R φ, φ = ω_B × p_BF + J_BF v_leg (base frame), and its Jacobians into
/// foot_*_, restricted to the columns ω_B depends on (see computeDerivativesImpl).
template <bool kFull>
void CentroidalDynamics::footVelocityLinearizationImpl(int leg) {
  constexpr int kL = state_index::kAngularMomentum;
  constexpr int kOmegaCols =
      kFull ? kStateDim - kL : state_index::kBaseOrientation + 3 - kL;
  const LegChainData& d = legs_[leg];
  const int qcol = state_index::jointPositions(leg);
  const int vcol = input_index::jointVelocities(leg);
  const Eigen::Vector3d v_leg = u_.segment<3>(vcol);
  const Eigen::Vector3d phi = omega_B_.cross(d.p_BF) + d.J_BF * v_leg;
  foot_v_WF_ = v_WB_ + R_WB_ * phi;
  const Eigen::Matrix3d R_rx = R_WB_ * skew(d.p_BF);  // R (∂ω_B × p_BF) = −R [p_BF]× ∂ω_B
  foot_dv_ds_ = dvWB_ds_;
  foot_dv_ds_.middleCols<kOmegaCols>(kL).noalias() -=
      R_rx * domegaB_ds_.middleCols<kOmegaCols>(kL);
  foot_dv_ds_.block<3, 3>(0, state_index::kBaseOrientation) +=
      rotatedVectorJacobianZyx(R_WB_ * phi, E_W_);
  foot_dv_ds_.block<3, 3>(0, qcol).noalias() +=
      R_WB_ * (skew(omega_B_) * d.J_BF + legChainFootVelocityDerivative(d, v_leg));
  if constexpr (kFull) {
    foot_dv_du_ = dvWB_du_;
    foot_dv_du_.rightCols<kNumJoints>().noalias() -=
        R_rx * domegaB_du_.rightCols<kNumJoints>();
  } else {
    foot_dv_du_.setZero();  // the SRBD base twist does not depend on u
  }
  foot_dv_du_.block<3, 3>(0, vcol).noalias() += R_WB_ * d.J_BF;
}

Eigen::Vector3d CentroidalDynamics::footVelocityValue(int leg) const {
  const LegChainData& d = legs_[leg];
  const Eigen::Vector3d v_leg = u_.segment<3>(input_index::jointVelocities(leg));
  return v_WB_ + R_WB_ * (omega_B_.cross(d.p_BF) + d.J_BF * v_leg);
}

}  // namespace legged_nmpc
