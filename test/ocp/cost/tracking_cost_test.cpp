#include "legged_nmpc/ocp/cost/tracking_cost.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "ocp/locomotion_test_setup.h"

namespace legged_nmpc {
namespace {

using test::AnymalSetup;

TEST(TrackingCost, QIsTheDiagonalOfTheTables) {
  const StateVector q = stateWeightDiagonal(AnymalSetup::get().task.weights);
  const double expected[24] = {15, 15, 30, 5, 10, 10, 500, 500, 500, 100, 200, 200,
                               20, 20, 20, 20, 20, 20, 20, 20, 20, 20, 20, 20};
  for (int i = 0; i < 24; ++i) EXPECT_EQ(q(i), expected[i]) << i;
}

TEST(TrackingCost, RMapsFootVelocityWeightsThroughTheNominalLegJacobian) {
  const AnymalSetup& a = AnymalSetup::get();
  const auto J = nominalLegJacobians(a.model, a.legs);
  const TrackingCost cost(a.task.weights, J);
  const auto& R = cost.inputWeights();
  // Forces: 1.0 × 1e-3 (ERRATA 3), diagonal.
  EXPECT_LT(((R.topLeftCorner<12, 12>() - 1e-3 * Eigen::Matrix<double, 12, 12>::Identity())
                .cwiseAbs().maxCoeff()), 1e-18);
  EXPECT_EQ((R.topRightCorner<12, 12>().cwiseAbs().maxCoeff()), 0.0);
  // Joint velocities: ½ v_jᵀ R v_j = ½ 5.0 ‖J v_leg‖² (ERRATA 3-4), legs decoupled.
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  InputVector u = InputVector::Zero();
  for (int i = 12; i < 24; ++i) u(i) = g(rng);
  double expected = 0.0;
  for (int leg = 0; leg < 4; ++leg) {
    expected += 0.5 * 5.0 * (J[leg] * u.segment<3>(12 + 3 * leg)).squaredNorm();
  }
  EXPECT_NEAR(cost.inputValue(u, InputVector::Zero()), expected, 1e-12 * expected);
  EXPECT_EQ((R.block<3, 3>(12, 15).cwiseAbs().maxCoeff()), 0.0);
  // J is the foot-relative-to-base Jacobian: a ANYmal leg of ~0.57 m length, full rank.
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_GT(std::abs(J[leg].determinant()), 1e-3);
    EXPECT_GT(J[leg].norm(), 0.3);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 24, 24>> eig(R);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  EXPECT_LT((R - R.transpose()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(TrackingCost, GradientAndHessianAreExact) {
  const AnymalSetup& a = AnymalSetup::get();
  const TrackingCost cost(a.task.weights, nominalLegJacobians(a.model, a.legs));
  std::mt19937 rng(2);
  std::normal_distribution<double> g;
  StateVector s, s_ref;
  InputVector u, u_ref;
  for (int i = 0; i < 24; ++i) {
    s(i) = g(rng);
    s_ref(i) = g(rng);
    u(i) = 50 * g(rng);
    u_ref(i) = 50 * g(rng);
  }
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(24, 24), R = Eigen::MatrixXd::Zero(24, 24);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(24), r = Eigen::VectorXd::Zero(24);
  const double w = 0.015;
  cost.addStateQuadratic(w, s, s_ref, Q, q);
  cost.addInputQuadratic(w, u, u_ref, R, r);
  const auto fs = [&](const Eigen::VectorXd& x) {
    return Eigen::VectorXd::Constant(1, w * cost.terminalValue(x, s_ref));
  };
  const auto fu = [&](const Eigen::VectorXd& x) {
    return Eigen::VectorXd::Constant(1, w * cost.inputValue(x, u_ref));
  };
  EXPECT_LT(test::relativeError(q.transpose(), test::numericalJacobian(fs, s, 1e-5)), 1e-6);
  EXPECT_LT(test::relativeError(r.transpose(), test::numericalJacobian(fu, u, 1e-4)), 1e-6);
  // The cost is quadratic: the second-order model is exact for any step.
  StateVector ds;
  InputVector du;
  for (int i = 0; i < 24; ++i) {
    ds(i) = g(rng);
    du(i) = g(rng);
  }
  const double model = w * cost.value(s, s_ref, u, u_ref) + q.dot(ds) + r.dot(du) +
                       0.5 * ds.dot(Q * ds) + 0.5 * du.dot(R * du);
  EXPECT_NEAR(w * cost.value(s + ds, s_ref, u + du, u_ref), model, 1e-9 * std::abs(model));
  EXPECT_DOUBLE_EQ(cost.value(s_ref, s_ref, u_ref, u_ref), 0.0);
}

}  // namespace
}  // namespace legged_nmpc
