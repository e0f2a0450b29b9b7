#include "legged_nmpc/model/crba.h"

#include <gtest/gtest.h>

#include "legged_nmpc/model/rnea.h"
#include "model/model_test_utils.h"

namespace legged_nmpc {
namespace {

using testing::anymalModel;
using testing::MujocoOracle;
using testing::randomConfiguration;
using testing::randomVector;
using testing::relativeError;
using testing::sourcePath;

// M = T^T M_mj T on 100 random configurations (T maps our v to MuJoCo's qvel).
TEST(Crba, MatchesMujocoFullM) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  MujocoOracle mj(sourcePath("urdf/anymal_c.xml"), model);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
    mj.set(q, zero, zero);
    const Eigen::MatrixXd T = mj.velocityMap(q);
    const Eigen::MatrixXd M_expected = T.transpose() * mj.massMatrix() * T;
    const Eigen::MatrixXd& M = crba(model, data, q);
    EXPECT_LT(relativeError(M, M_expected), 1e-8) << "trial " << trial;
    EXPECT_LT((M - M.transpose()).norm(), 1e-12);
  }
}

// The two algorithms are independent: RNEA(q, v, a) - RNEA(q, v, 0) = M(q) a.
TEST(Crba, ConsistentWithRnea) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  std::mt19937 rng(12);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng);
    const Eigen::VectorXd a = randomVector(model.nv(), rng);
    const Eigen::MatrixXd M = crba(model, data, q);
    const Eigen::VectorXd b = nonLinearEffects(model, data, q, v);
    const Eigen::VectorXd tau = rnea(model, data, q, v, a);
    EXPECT_LT(relativeError(tau - b, M * a), 1e-10) << "trial " << trial;
  }
}

// (1/2) v^T M v is the kinetic energy: compare with the sum over MuJoCo's bodies.
TEST(Crba, KineticEnergyMatchesMujoco) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  MujocoOracle mj(sourcePath("urdf/anymal_c.xml"), model);
  std::mt19937 rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng);
    mj.set(q, v, Eigen::VectorXd::Zero(model.nv()));
    const Eigen::Map<const Eigen::VectorXd> qvel(mj.d()->qvel, model.nv());
    const double energy_mj = 0.5 * qvel.dot(mj.massMatrix() * qvel);
    const double energy = 0.5 * v.dot(crba(model, data, q) * v);
    EXPECT_NEAR(energy, energy_mj, 1e-9 * std::max(1.0, energy_mj));
  }
}

TEST(Crba, RejectsWrongConfigurationSize) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(17);
  try {
    crba(model, data, q);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q has size 17, expected 18 (nq)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace legged_nmpc
