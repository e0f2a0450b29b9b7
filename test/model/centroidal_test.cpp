#include "legged_nmpc/model/centroidal.h"

#include <gtest/gtest.h>

#include "legged_nmpc/model/configuration.h"
#include "model/model_test_utils.h"

namespace legged_nmpc {
namespace {

using testing::anymalModel;
using testing::MujocoOracle;
using testing::randomConfiguration;
using testing::randomVector;
using testing::relativeError;
using testing::sourcePath;

TEST(Centroidal, CenterOfMassMatchesMujocoSubtreeCom) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  MujocoOracle mj(sourcePath("urdf/anymal_c.xml"), model);
  EXPECT_NEAR(model.totalMass(), mj.totalMass(), 1e-12);
  std::mt19937 rng(41);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
    mj.set(q, zero, zero);
    EXPECT_LT((centerOfMass(model, data, q) - mj.subtreeCom()).norm(), 1e-12);
    // The composite-inertia path of the CMM gives the same CoM.
    centroidalMomentumMatrix(model, data, q);
    EXPECT_LT((data.com - mj.subtreeCom()).norm(), 1e-12);
    EXPECT_NEAR(data.mass, mj.totalMass(), 1e-12);
  }
}

TEST(Centroidal, MomentumMatchesMujocoSubtreeMomentum) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  MujocoOracle mj(sourcePath("urdf/anymal_c.xml"), model);
  std::mt19937 rng(42);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng);
    mj.set(q, v, Eigen::VectorXd::Zero(model.nv()));
    const Eigen::Matrix<double, 6, 1> h = centroidalMomentum(model, data, q, v);
    EXPECT_LT(relativeError(h, mj.centroidalMomentum()), 1e-8) << "trial " << trial;
    EXPECT_LT(relativeError(data.Ag * v, h), 1e-14);
    // CoM velocity from the kinematic sum agrees with the CMM's linear rows.
    centerOfMass(model, data, q, v);
    EXPECT_LT((data.vcom - h.head<3>() / model.totalMass()).norm(), 1e-10);
  }
}

// The CoM velocity is the derivative of the CoM along q (+) eps v.
TEST(Centroidal, CenterOfMassVelocityMatchesFiniteDifferences) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  std::mt19937 rng(43);
  const double eps = 1e-6;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng);
    const Eigen::Vector3d c_plus =
        centerOfMass(model, data, integrateConfiguration(model, q, v, eps));
    const Eigen::Vector3d c_minus =
        centerOfMass(model, data, integrateConfiguration(model, q, v, -eps));
    centerOfMass(model, data, q, v);
    const Eigen::Vector3d fd = (c_plus - c_minus) / (2 * eps);
    EXPECT_LT((data.vcom - fd).norm() / std::max(1.0, fd.norm()), 1e-6);
  }
}

TEST(Centroidal, BaseMomentumMatrixHasTheDocumentedStructure) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  std::mt19937 rng(44);
  const Eigen::VectorXd q = randomConfiguration(model, rng);
  centroidalMomentumMatrix(model, data, q);
  const Eigen::Matrix<double, 6, 6> A_b = baseMomentumMatrix(data);
  const double m = model.totalMass();
  EXPECT_LT((A_b.topLeftCorner<3, 3>() - m * Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT((A_b.topRightCorner<3, 3>() + m * skew(data.com - q.head<3>())).norm(), 1e-12);
  EXPECT_EQ((A_b.bottomLeftCorner<3, 3>().norm()), 0.0);
  EXPECT_LT((A_b.bottomRightCorner<3, 3>() - data.I_com).norm(), 1e-14);
  const Eigen::MatrixXd A_j = jointMomentumMatrix(model, data);
  EXPECT_EQ(A_j, data.Ag.rightCols(model.nj()));
}

TEST(Centroidal, BaseTwistFromMomentumInvertsTheCmm) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  std::mt19937 rng(45);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng);
    const Eigen::Matrix<double, 6, 1> h = centroidalMomentum(model, data, q, v);
    const Eigen::Matrix<double, 6, 1> twist =
        baseTwistFromMomentum(model, data, q, h, v.tail(model.nj()));
    EXPECT_LT((twist - v.head<6>()).norm(), 1e-10 * std::max(1.0, v.head<6>().norm()));
    // Same as a general LU solve of A_b.
    const Eigen::Matrix<double, 6, 6> A_b = baseMomentumMatrix(data);
    const Eigen::Matrix<double, 6, 1> lu =
        A_b.lu().solve(h - jointMomentumMatrix(model, data) * v.tail(model.nj()));
    EXPECT_LT((twist - lu).norm(), 1e-10 * std::max(1.0, lu.norm()));
  }
}

TEST(Centroidal, RejectsWrongSizes) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(18);
  const Eigen::Matrix<double, 6, 1> h = Eigen::Matrix<double, 6, 1>::Zero();
  try {
    baseTwistFromMomentum(model, data, q, h, Eigen::VectorXd::Zero(11));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("v_j has size 11, expected 12 (nj)"), std::string::npos)
        << e.what();
  }
  try {
    centroidalMomentumMatrix(model, data, Eigen::VectorXd::Zero(17));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q has size 17, expected 18 (nq)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace legged_nmpc
