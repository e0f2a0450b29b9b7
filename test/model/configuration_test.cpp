#include "legged_nmpc/model/configuration.h"

#include <gtest/gtest.h>

#include "legged_nmpc/model/kinematics.h"
#include "model/model_test_utils.h"

namespace legged_nmpc {
namespace {

using testing::anymalLegs;
using testing::anymalModel;
using testing::randomConfiguration;
using testing::randomVector;

TEST(Configuration, NeutralConfigurationStandsOnTheGround) {
  const RobotModel& model = anymalModel();
  const Eigen::VectorXd q = neutralConfiguration(model, anymalLegs());
  ASSERT_EQ(q.size(), 18);
  EXPECT_DOUBLE_EQ(q(2), anymalLegs().nominal_base_height);
  EXPECT_EQ(q.segment<3>(3).norm(), 0.0);
  EXPECT_EQ(q.tail(12), anymalLegs().default_joint_positions);
  RobotData data(model);
  forwardKinematics(model, data, q);
  // The nominal height is chosen so that the feet (foot frames) are near the ground.
  for (const Eigen::Vector3d& p : footPositions(model, data)) EXPECT_NEAR(p.z(), 0.0, 0.03);
}

TEST(Configuration, EulerExtractionInvertsTheRotation) {
  std::mt19937 rng(71);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), tilt(-1.5, 1.5);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d th(yaw(rng), tilt(rng), tilt(rng));
    const Eigen::Vector3d back = eulerZyxFromRotationMatrix<double>(rotationMatrixZyx(th), th);
    EXPECT_LT((back - th).norm(), 1e-12);
    // Unwrapping: an angle 2 pi away comes back on the requested branch.
    const Eigen::Vector3d near = th + Eigen::Vector3d(2 * M_PI, 0, -2 * M_PI);
    EXPECT_LT((eulerZyxFromRotationMatrix<double>(rotationMatrixZyx(th), near) - near).norm(),
              1e-12);
  }
}

// d/dt q along integrate: p' = v_WB, theta' = E_W^-1 omega, q_j' = v_j.
TEST(Configuration, IntegrationFollowsTheVelocity) {
  const RobotModel& model = anymalModel();
  std::mt19937 rng(72);
  const double eps = 1e-6;
  for (int i = 0; i < 100; ++i) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng);
    const Eigen::VectorXd dq =
        (integrateConfiguration(model, q, v, eps) - integrateConfiguration(model, q, v, -eps)) /
        (2 * eps);
    EXPECT_LT((dq.head<3>() - v.head<3>()).norm(), 1e-8);
    const Eigen::Vector3d theta = q.segment<3>(3);
    const Eigen::Vector3d rates =
        eulerZyxRatesFromWorldAngularVelocity<double>(theta, v.segment<3>(3));
    EXPECT_LT((dq.segment<3>(3) - rates).norm(), 1e-6 * std::max(1.0, rates.norm()));
    EXPECT_LT((dq.tail(12) - v.tail(12)).norm(), 1e-8);
  }
  EXPECT_THROW(integrateConfiguration(model, Eigen::VectorXd::Zero(17),
                                      Eigen::VectorXd::Zero(18), 0.1),
               std::invalid_argument);
}

}  // namespace
}  // namespace legged_nmpc
