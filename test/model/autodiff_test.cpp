// The model's algorithms instantiated with Eigen::AutoDiffScalar (what the centroidal dynamics
// does to get exact derivatives): values equal the double path and derivatives match central
// finite differences in the raw coordinates q = [p_WB, theta_WB ZYX, q_j].
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>  // needs Eigen/Core first

#include "legged_nmpc/model/model.h"
#include "model/model_test_utils.h"

namespace legged_nmpc {
namespace {

using testing::anymalModel;
using testing::randomConfiguration;
using testing::randomVector;

constexpr int kNq = 18;
using Derivatives = Eigen::Matrix<double, kNq, 1>;
using AD = Eigen::AutoDiffScalar<Derivatives>;
using VectorAD = Eigen::Matrix<AD, kNq, 1>;

VectorAD seeded(const Eigen::VectorXd& q) {
  VectorAD q_ad;
  for (int i = 0; i < kNq; ++i) q_ad(i) = AD(q(i), Derivatives::Unit(i));
  return q_ad;
}

/// Stacks what the centroidal dynamics needs from q: feet (12), CoM (3), A v (6) for a fixed v.
template <typename Scalar, typename Vector>
Eigen::Matrix<Scalar, 21, 1> outputs(const RobotModel& model, RobotDataTpl<Scalar>& data,
                                     const Vector& q, const Eigen::VectorXd& v) {
  Eigen::Matrix<Scalar, 21, 1> y;
  forwardKinematics(model, data, q);
  const auto& p_WF = footPositions(model, data);
  for (int leg = 0; leg < 4; ++leg) y.template segment<3>(3 * leg) = p_WF[leg];
  y.template segment<3>(12) = centerOfMass(model, data, q);
  const auto& A = centroidalMomentumMatrix(model, data, q);
  Vector6Tpl<Scalar> h = Vector6Tpl<Scalar>::Zero();
  for (int i = 0; i < model.nv(); ++i) h += A.col(i) * Scalar(v(i));
  y.template tail<6>() = h;
  return y;
}

TEST(AutoDiff, KinematicsComAndCmmDerivativesMatchFiniteDifferences) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  RobotDataTpl<AD> ad(model);
  std::mt19937 rng(81);
  const double eps = 1e-6;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng);
    const Eigen::Matrix<AD, 21, 1> y_ad = outputs(model, ad, seeded(q), v);
    const Eigen::Matrix<double, 21, 1> y = outputs(model, data, q, v);
    Eigen::Matrix<double, 21, kNq> dy_ad, dy_fd;
    for (int r = 0; r < 21; ++r) {
      EXPECT_NEAR(y_ad(r).value(), y(r), 1e-12);
      dy_ad.row(r) = y_ad(r).derivatives().transpose();
    }
    for (int i = 0; i < kNq; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp(i) += eps;
      qm(i) -= eps;
      dy_fd.col(i) = (outputs(model, data, qp, v) - outputs(model, data, qm, v)) / (2 * eps);
    }
    EXPECT_LT((dy_ad - dy_fd).norm() / std::max(1.0, dy_fd.norm()), 1e-6) << "trial " << trial;
  }
}

// The AD derivative of the foot position along dq/dt = [v_WB, E_W^-1 omega, v_j] is the foot
// Jacobian's linear rows times v: ties the AD path to the analytic Jacobian.
TEST(AutoDiff, FootPositionDerivativeEqualsTheFootJacobian) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  RobotDataTpl<AD> ad(model);
  std::mt19937 rng(82);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng);
    Eigen::VectorXd qdot = v;
    qdot.segment<3>(3) = eulerZyxRatesFromWorldAngularVelocity<double>(
        Eigen::Vector3d(q.segment<3>(3)), Eigen::Vector3d(v.segment<3>(3)));
    const auto& J = footJacobians(model, data, q);
    forwardKinematics(model, ad, seeded(q));
    const auto& p_ad = footPositions(model, ad);
    for (int leg = 0; leg < 4; ++leg) {
      Eigen::Vector3d rate;
      for (int k = 0; k < 3; ++k) rate(k) = p_ad[leg](k).derivatives().dot(qdot);
      EXPECT_LT((rate - J[leg].topRows<3>() * v).norm(), 1e-10);
    }
  }
}

// The dynamics also instantiate with AD and give the double values.
TEST(AutoDiff, DynamicsInstantiateWithAutoDiff) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  RobotDataTpl<AD> ad(model);
  std::mt19937 rng(83);
  const Eigen::VectorXd q = randomConfiguration(model, rng);
  const Eigen::VectorXd v = randomVector(model.nv(), rng), a = randomVector(model.nv(), rng);
  const VectorAD q_ad = seeded(q);
  const VectorAD v_ad = v.cast<AD>(), a_ad = a.cast<AD>();
  const auto& tau_ad = rnea(model, ad, q_ad, v_ad, a_ad);
  const Eigen::VectorXd& tau = rnea(model, data, q, v, a);
  for (int i = 0; i < model.nv(); ++i) EXPECT_NEAR(tau_ad(i).value(), tau(i), 1e-10);
  const auto& M_ad = crba(model, ad, q_ad);
  const Eigen::MatrixXd& M = crba(model, data, q);
  for (int i = 0; i < model.nv(); ++i) {
    for (int j = 0; j < model.nv(); ++j) EXPECT_NEAR(M_ad(i, j).value(), M(i, j), 1e-12);
  }
  centroidalMomentum(model, ad, q_ad, v_ad);
  const Vector6Tpl<AD> twist = computeBaseTwistFromMomentum(
      model, ad, ad.hg, Eigen::Matrix<AD, 12, 1>(v_ad.tail<12>()));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(twist(i).value(), v(i), 1e-10);
}

}  // namespace
}  // namespace legged_nmpc
