#include "legged_nmpc/model/rnea.h"

#include <gtest/gtest.h>

#include "model/model_test_utils.h"

namespace legged_nmpc {
namespace {

using testing::anymalModel;
using testing::MujocoOracle;
using testing::randomConfiguration;
using testing::randomVector;
using testing::relativeError;
using testing::sourcePath;

TEST(Rnea, InverseDynamicsMatchesMujocoInverse) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  MujocoOracle mj(sourcePath("urdf/anymal_c.xml"), model);
  std::mt19937 rng(21);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng);
    const Eigen::VectorXd a = randomVector(model.nv(), rng, 5.0);
    mj.set(q, v, a);
    const Eigen::MatrixXd T = mj.velocityMap(q);
    const Eigen::VectorXd expected = T.transpose() * mj.inverseDynamics();
    EXPECT_LT(relativeError(rnea(model, data, q, v, a), expected), 1e-8) << "trial " << trial;
  }
}

TEST(Rnea, BiasMatchesMujocoQfrcBias) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  MujocoOracle mj(sourcePath("urdf/anymal_c.xml"), model);
  std::mt19937 rng(22);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng, 2.0);
    mj.set(q, v, Eigen::VectorXd::Zero(model.nv()));
    const Eigen::MatrixXd T = mj.velocityMap(q);
    EXPECT_LT(relativeError(nonLinearEffects(model, data, q, v), T.transpose() * mj.bias()), 1e-8)
        << "trial " << trial;
  }
}

TEST(Rnea, GravityMatchesMujocoAtRest) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  MujocoOracle mj(sourcePath("urdf/anymal_c.xml"), model);
  std::mt19937 rng(23);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
    mj.set(q, zero, zero);
    const Eigen::VectorXd& g = computeGeneralizedGravity(model, data, q);
    EXPECT_LT(relativeError(g, mj.velocityMap(q).transpose() * mj.bias()), 1e-8);
    // The base force balances the weight: m g upward, whatever the pose.
    EXPECT_NEAR(g(2), model.totalMass() * kGravity, 1e-9);
    EXPECT_NEAR(g.head<2>().norm(), 0.0, 1e-9);
  }
}

TEST(Rnea, RejectsWrongSizes) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(18), v = Eigen::VectorXd::Zero(18);
  const Eigen::VectorXd short_v = Eigen::VectorXd::Zero(12);
  auto message = [&](auto&& call) {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([&] { rnea(model, data, q, short_v, v); })
                .find("v has size 12, expected 18 (nv)"),
            std::string::npos);
  EXPECT_NE(message([&] { rnea(model, data, q, v, short_v); })
                .find("a has size 12, expected 18 (nv)"),
            std::string::npos);
  EXPECT_NE(message([&] { nonLinearEffects(model, data, Eigen::VectorXd::Zero(17), v); })
                .find("q has size 17, expected 18 (nq)"),
            std::string::npos);
}

}  // namespace
}  // namespace legged_nmpc
