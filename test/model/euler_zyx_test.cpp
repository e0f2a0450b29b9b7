#include "legged_nmpc/model/euler_zyx.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace legged_nmpc {
namespace {

Eigen::Vector3d randomEuler(std::mt19937& rng) {
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), tilt(-1.2, 1.2);
  return {yaw(rng), tilt(rng), tilt(rng)};
}

TEST(EulerZyx, RotationMatchesAxisAngleProduct) {
  std::mt19937 rng(1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d th = randomEuler(rng);
    const Eigen::Matrix3d expected =
        (Eigen::AngleAxisd(th(0), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(th(1), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(th(2), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    EXPECT_LT((rotationMatrixZyx(th) - expected).norm(), 1e-14);
  }
}

// omega_W^ = dR/dt R^T: check E_W against a central difference of the rotation matrix.
TEST(EulerZyx, AngularVelocityMapMatchesFiniteDifference) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d th = randomEuler(rng);
    const Eigen::Vector3d rate(n(rng), n(rng), n(rng));
    const double h = 1e-6;
    const Eigen::Matrix3d dR =
        (rotationMatrixZyx<double>(th + h * rate) - rotationMatrixZyx<double>(th - h * rate)) /
        (2 * h);
    const Eigen::Matrix3d W = dR * rotationMatrixZyx(th).transpose();
    const Eigen::Vector3d omega_fd(W(2, 1), W(0, 2), W(1, 0));
    const Eigen::Vector3d omega = angularVelocityMapWorldZyx(th) * rate;
    EXPECT_LT((omega - omega_fd).norm(), 1e-8 * (1 + omega.norm()));
    EXPECT_LT((inverseAngularVelocityMapWorldZyx(th) * angularVelocityMapWorldZyx(th) -
               Eigen::Matrix3d::Identity())
                  .norm(),
              1e-12);
    EXPECT_LT((eulerZyxRatesFromWorldAngularVelocity(th, omega) - rate).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace legged_nmpc
