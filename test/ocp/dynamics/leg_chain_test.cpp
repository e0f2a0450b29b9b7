// LegChain: the per-leg base-frame quantities against the rigid-body model (ANYmal C with the
// base at the origin) and every derivative identity against central finite differences, on
// ANYmal's legs and on random chains with skew joint axes (ANYmal's are axis-aligned).
#include "legged_nmpc/ocp/dynamics/leg_chain.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <functional>
#include <random>

#include "legged_nmpc/model/model.h"
#include "legged_nmpc/ocp/dynamics/centroidal_dynamics.h"
#include "ocp/centroidal_test_robot.h"

namespace legged_nmpc {
namespace {

using testing::AnymalC;

const AnymalC& robot() {
  static const AnymalC r;
  return r;
}

Eigen::Vector3d randomVector3(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return {n(rng), n(rng), n(rng)};
}

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  return Eigen::Quaterniond(Eigen::Vector4d(randomVector3(rng, 1.0).homogeneous()).normalized())
      .toRotationMatrix();
}

/// A chain with random skew axes, placements and positive-definite inertias.
LegChain randomChain(std::mt19937& rng) {
  std::uniform_real_distribution<double> mass(0.5, 3.0);
  LegChain leg;
  for (int i = 0; i < 3; ++i) {
    leg.R_PJ[i] = randomRotation(rng);
    leg.p_PJ[i] = randomVector3(rng, 0.2);
    leg.axis_J[i] = randomVector3(rng, 1.0).normalized();
    const Eigen::Matrix3d Rb = randomRotation(rng);
    const Eigen::Vector3d principal = randomVector3(rng, 0.01).cwiseAbs() +
                                      Eigen::Vector3d::Constant(0.002);
    leg.links[i] = Inertia(mass(rng), randomVector3(rng, 0.1),
                           Rb * principal.asDiagonal() * Rb.transpose());
  }
  leg.p_LF = randomVector3(rng, 0.3);
  return leg;
}

/// Central difference of g(q) (n outputs) at q (n × 3).
template <int N>
Eigen::Matrix<double, N, 3> centralDifference(
    const std::function<Eigen::Matrix<double, N, 1>(const Eigen::Vector3d&)>& g,
    const Eigen::Vector3d& q) {
  const double h = 1e-6;
  Eigen::Matrix<double, N, 3> J;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d qp = q, qm = q;
    qp(k) += h;
    qm(k) -= h;
    J.col(k) = (g(qp) - g(qm)) / (2 * h);
  }
  return J;
}

LegChainData evaluate(const LegChain& leg, const Eigen::Vector3d& q) {
  LegChainData d;
  legChainKinematics(leg, q, &d);
  legChainComposites(leg, &d);
  return d;
}

/// Checks every derivative of @p leg at @p q against finite differences.
void expectDerivativesMatchFiniteDifferences(const LegChain& leg, const Eigen::Vector3d& q,
                                             const Eigen::Vector3d& v) {
  const LegChainData d = evaluate(leg, q);
  const double tol = 1e-7;
  // Foot point.
  const Eigen::Matrix3d J_fd = centralDifference<3>(
      [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return evaluate(leg, x).p_BF; }, q);
  EXPECT_LT((d.J_BF - J_fd).norm(), tol);
  // First moment: its Jacobian is the linear part of the momentum matrix.
  const Eigen::Matrix3d dM_fd = centralDifference<3>(
      [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
        return evaluate(leg, x).first_moment_sub[0];
      },
      q);
  EXPECT_LT((d.momentum_matrix.bottomRows<3>() - dM_fd).norm(), tol);
  // Rotational inertia about O.
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d qp = q, qm = q;
    qp(k) += 1e-6;
    qm(k) -= 1e-6;
    const Eigen::Matrix3d dTheta_fd =
        (evaluate(leg, qp).inertia_sub[0] - evaluate(leg, qm).inertia_sub[0]) / 2e-6;
    EXPECT_LT((legChainInertiaDerivative(d, k) - dTheta_fd).norm(), tol) << "joint " << k;
  }
  // Momentum of the joint motion.
  const Eigen::Matrix<double, 6, 3> dh_fd = centralDifference<6>(
      [&](const Eigen::Vector3d& x) -> Eigen::Matrix<double, 6, 1> {
        return evaluate(leg, x).momentum_matrix * v;
      },
      q);
  EXPECT_LT((legChainMomentumDerivative(d, v) - dh_fd).norm(), tol);
  // Foot velocity relative to the base.
  const Eigen::Matrix3d dJv_fd = centralDifference<3>(
      [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return evaluate(leg, x).J_BF * v; }, q);
  EXPECT_LT((legChainFootVelocityDerivative(d, v) - dJv_fd).norm(), tol);
}

// The chain's quantities equal the rigid-body model's with the base at the origin (B = W).
TEST(LegChain, AnymalLegsMatchRigidBodyModel) {
  const AnymalC& r = robot();
  const CentroidalModelParameters params =
      centroidalModelParameters(r.model, r.legs.default_joint_positions);
  RobotData data(r.model);
  std::mt19937 rng(901);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(18);
    q.tail<kNumJoints>() = testing::randomJointPositions(r.model, rng);
    const auto& A = centroidalMomentumMatrix(r.model, data, q);
    const Eigen::Vector3d p_WC = data.com;
    footPositions(r.model, data);
    Eigen::Vector3d first_moment = params.base.mass * params.base.com;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegChainData d = evaluate(params.legs[leg], q.segment<3>(6 + 3 * leg));
      EXPECT_LT((d.p_BF - data.p_WF[leg]).norm(), 1e-12);
      first_moment += d.first_moment_sub[0];
      for (int k = 0; k < 3; ++k) {
        // The model's A_j column is about the CoM: angular = about O − p_WC × linear.
        const Eigen::Matrix<double, 6, 1> col = A.col(6 + 3 * leg + k);
        const Eigen::Vector3d lin = d.momentum_matrix.block<3, 1>(3, k);
        EXPECT_LT((col.head<3>() - lin).norm(), 1e-12);
        const Eigen::Vector3d ang_O = d.momentum_matrix.block<3, 1>(0, k);
        EXPECT_LT((col.tail<3>() - (ang_O - p_WC.cross(lin))).norm(), 1e-12);
      }
    }
    EXPECT_LT((first_moment / r.model.totalMass() - p_WC).norm(), 1e-12);
  }
}

TEST(LegChain, DerivativesMatchFiniteDifferencesOnAnymalLegs) {
  const AnymalC& r = robot();
  const CentroidalModelParameters params =
      centroidalModelParameters(r.model, r.legs.default_joint_positions);
  std::mt19937 rng(902);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix<double, kNumJoints, 1> q = testing::randomJointPositions(r.model, rng);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " leg " + std::to_string(leg));
      expectDerivativesMatchFiniteDifferences(params.legs[leg], q.segment<3>(3 * leg),
                                              randomVector3(rng, 1.0));
    }
  }
}

TEST(LegChain, DerivativesMatchFiniteDifferencesOnRandomSkewChains) {
  std::mt19937 rng(903);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (int trial = 0; trial < 50; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const LegChain leg = randomChain(rng);
    const Eigen::Vector3d q(angle(rng), angle(rng), angle(rng));
    expectDerivativesMatchFiniteDifferences(leg, q, randomVector3(rng, 1.0));
  }
}

// Joints about ±e_x, ±e_y, ±e_z take the column-rotation path of legChainKinematics (the skew
// chains above take the general one): against the plain composition
// R_BL[i] = R_BL[i-1] R_PJ[i] Rot(axis_i, q_i) with Eigen's AngleAxis, and finite differences.
TEST(LegChain, CoordinateAxisJointsMatchThePlainComposition) {
  std::mt19937 rng(41);
  const Eigen::Vector3d axes[6] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                   Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
  for (int trial = 0; trial < 24; ++trial) {
    LegChain leg = randomChain(rng);
    for (int i = 0; i < 3; ++i) leg.axis_J[i] = axes[(trial + 2 * i) % 6];
    const Eigen::Vector3d q = randomVector3(rng, 1.0);
    LegChainData d;
    legChainKinematics(leg, q, &d);
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      p += R * leg.p_PJ[i];
      R = R * leg.R_PJ[i];
      EXPECT_LT((d.a[i] - R * leg.axis_J[i]).norm(), 1e-14) << "trial " << trial;
      R = R * Eigen::AngleAxisd(q(i), leg.axis_J[i]).toRotationMatrix();
      EXPECT_LT((d.R_BL[i] - R).norm(), 1e-14) << "trial " << trial << " joint " << i;
      EXPECT_LT((d.o[i] - p).norm(), 1e-14);
    }
    EXPECT_LT((d.p_BF - (p + R * leg.p_LF)).norm(), 1e-14);
    expectDerivativesMatchFiniteDifferences(leg, q, randomVector3(rng, 1.0));
  }
}

// Momentum of the joint motion against the definition Σ_k (I_k ω_k + m_k p_k × ṗ_k), with the
// link velocities from finite differences of the link poses along q + t v.
TEST(LegChain, MomentumMatrixIsMomentumOfTheJointMotion) {
  std::mt19937 rng(904);
  for (int trial = 0; trial < 20; ++trial) {
    const LegChain leg = randomChain(rng);
    const Eigen::Vector3d q = randomVector3(rng, 1.0), v = randomVector3(rng, 1.0);
    const double h = 1e-6;
    const LegChainData d = evaluate(leg, q), dp = evaluate(leg, q + h * v),
                       dm = evaluate(leg, q - h * v);
    Eigen::Vector3d angular = Eigen::Vector3d::Zero(), linear = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const Inertia& link = leg.links[k];
      auto com = [&](const LegChainData& x) {
        return Eigen::Vector3d(x.o[k] + x.R_BL[k] * link.com);
      };
      const Eigen::Vector3d p = com(d), p_dot = (com(dp) - com(dm)) / (2 * h);
      const Eigen::Matrix3d W = (dp.R_BL[k] - dm.R_BL[k]) / (2 * h) * d.R_BL[k].transpose();
      const Eigen::Vector3d omega(W(2, 1), W(0, 2), W(1, 0));
      linear += link.mass * p_dot;
      angular += d.R_BL[k] * link.I_c * d.R_BL[k].transpose() * omega +
                 link.mass * p.cross(p_dot);
    }
    const Eigen::Matrix<double, 6, 1> h_leg = d.momentum_matrix * v;
    EXPECT_LT((h_leg.head<3>() - angular).norm(), 1e-7);
    EXPECT_LT((h_leg.tail<3>() - linear).norm(), 1e-7);
  }
}

}  // namespace
}  // namespace legged_nmpc
