#include "legged_nmpc/model/euler_zyx_derivatives.h"

#include <gtest/gtest.h>

#include <random>

#include "legged_nmpc/model/euler_zyx.h"

namespace legged_nmpc {
namespace {

Eigen::Vector3d randomEuler(std::mt19937& rng) {
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), tilt(-1.2, 1.2);
  return {yaw(rng), tilt(rng), tilt(rng)};
}

Eigen::Vector3d randomVector(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return {n(rng), n(rng), n(rng)};
}

/// Central difference of fn(theta) (3-vector) w.r.t. theta (3×3).
template <typename Fn>
Eigen::Matrix3d centralDifference(const Fn& fn, const Eigen::Vector3d& theta) {
  const double h = 1e-6;
  Eigen::Matrix3d J;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d tp = theta, tm = theta;
    tp(k) += h;
    tm(k) -= h;
    J.col(k) = (fn(tp) - fn(tm)) / (2 * h);
  }
  return J;
}

TEST(EulerZyxDerivatives, BaseMapIsWorldMapInBaseCoordinates) {
  std::mt19937 rng(11);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d th = randomEuler(rng);
    const Eigen::Matrix3d R = rotationMatrixZyx(th);
    const Eigen::Matrix3d E_B = angularVelocityMapBaseZyx(th);
    EXPECT_LT((E_B - R.transpose() * angularVelocityMapWorldZyx(th)).norm(), 1e-14);
    EXPECT_LT((inverseAngularVelocityMapBaseZyx(th) * E_B - Eigen::Matrix3d::Identity()).norm(),
              1e-12);
    const Eigen::Vector3d w = randomVector(rng);
    EXPECT_LT((eulerZyxRatesFromBaseAngularVelocity(th, w) -
               inverseAngularVelocityMapBaseZyx(th) * w)
                  .norm(),
              1e-12);
    // The same rates as from the world angular velocity R w.
    EXPECT_LT((eulerZyxRatesFromBaseAngularVelocity(th, w) -
               eulerZyxRatesFromWorldAngularVelocity<double>(th, R * w))
                  .norm(),
              1e-12);
  }
}

TEST(EulerZyxDerivatives, RatesJacobianMatchesFiniteDifference) {
  std::mt19937 rng(12);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d th = randomEuler(rng);
    const Eigen::Vector3d w = randomVector(rng);
    const Eigen::Matrix3d J = eulerZyxRatesFromBaseAngularVelocityJacobian(th, w);
    const Eigen::Matrix3d J_fd = centralDifference(
        [&](const Eigen::Vector3d& t) { return eulerZyxRatesFromBaseAngularVelocity(t, w); }, th);
    EXPECT_LT((J - J_fd).norm(), 1e-7 * (1 + J.norm())) << "theta " << th.transpose();
    EXPECT_EQ(J.col(0).norm(), 0.0);  // E_B does not depend on yaw
  }
}

TEST(EulerZyxDerivatives, RotatedVectorJacobiansMatchFiniteDifference) {
  std::mt19937 rng(13);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d th = randomEuler(rng);
    const Eigen::Vector3d x = randomVector(rng);
    const Eigen::Matrix3d R = rotationMatrixZyx(th);
    const Eigen::Matrix3d E_W = angularVelocityMapWorldZyx(th);
    const Eigen::Matrix3d J = rotatedVectorJacobianZyx(R * x, E_W);
    const Eigen::Matrix3d J_fd = centralDifference(
        [&](const Eigen::Vector3d& t) -> Eigen::Vector3d { return rotationMatrixZyx(t) * x; }, th);
    EXPECT_LT((J - J_fd).norm(), 1e-8 * (1 + J.norm()));
    const Eigen::Matrix3d Jt = inverseRotatedVectorJacobianZyx(R, x, E_W);
    const Eigen::Matrix3d Jt_fd = centralDifference(
        [&](const Eigen::Vector3d& t) -> Eigen::Vector3d {
          return rotationMatrixZyx(t).transpose() * x;
        },
        th);
    EXPECT_LT((Jt - Jt_fd).norm(), 1e-8 * (1 + Jt.norm()));
  }
}

TEST(EulerZyxDerivatives, MapsFromOneTrigEvaluationEqualTheSeparateFunctions) {
  std::mt19937 rng(14);
  EulerZyxMaps maps;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d th = randomEuler(rng);
    const Eigen::Vector3d w = randomVector(rng);
    maps.compute(th);
    EXPECT_LT((maps.R_WB() - rotationMatrixZyx(th)).norm(), 1e-15);
    EXPECT_LT((maps.E_W() - angularVelocityMapWorldZyx(th)).norm(), 1e-15);
    EXPECT_LT((maps.E_B_inv() - inverseAngularVelocityMapBaseZyx(th)).norm(), 1e-14);
    EXPECT_LT((maps.ratesJacobian(w) - eulerZyxRatesFromBaseAngularVelocityJacobian(th, w)).norm(),
              1e-14);
  }
}

}  // namespace
}  // namespace legged_nmpc
