#include "legged_nmpc/model/spatial.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace legged_nmpc {
namespace {

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}
Eigen::Vector3d randomVector3(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return {n(rng), n(rng), n(rng)};
}
Vector6Tpl<double> randomVector6(std::mt19937& rng) {
  Vector6Tpl<double> x;
  x << randomVector3(rng), randomVector3(rng);
  return x;
}
SE3 randomSE3(std::mt19937& rng) { return SE3(randomRotation(rng), randomVector3(rng)); }
Inertia randomInertia(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.1, 3.0);
  const Eigen::Matrix3d R = randomRotation(rng);
  const Eigen::Vector3d d(u(rng), u(rng), u(rng));
  return Inertia(u(rng), randomVector3(rng), R * d.asDiagonal() * R.transpose());
}

/// The 6x6 motion transform of M_AB (Featherstone's X, for [v; w] ordering): m_A = X m_B.
Matrix6Tpl<double> motionMatrix(const SE3& M) {
  Matrix6Tpl<double> X = Matrix6Tpl<double>::Zero();
  X.topLeftCorner<3, 3>() = M.R;
  X.topRightCorner<3, 3>() = skew(M.p) * M.R;
  X.bottomRightCorner<3, 3>() = M.R;
  return X;
}

TEST(Spatial, ActionsAreTheClassicalMatrices) {
  std::mt19937 rng(61);
  for (int i = 0; i < 50; ++i) {
    const SE3 M = randomSE3(rng);
    const Vector6Tpl<double> m = randomVector6(rng), f = randomVector6(rng);
    const Matrix6Tpl<double> X = motionMatrix(M);
    EXPECT_LT((M.actMotion(m) - X * m).norm(), 1e-12);
    EXPECT_LT((M.actInvMotion(m) - X.inverse() * m).norm(), 1e-12);
    // Forces transform by X^-T, so power f.m is frame-independent.
    EXPECT_LT((M.actForce(f) - X.inverse().transpose() * f).norm(), 1e-12);
    EXPECT_LT((M.actInvForce(f) - X.transpose() * f).norm(), 1e-12);
    EXPECT_NEAR(M.actForce(f).dot(M.actMotion(m)), f.dot(m), 1e-12);
    const SE3 N = randomSE3(rng);
    EXPECT_LT((motionMatrix(M * N) - X * motionMatrix(N)).norm(), 1e-12);
    EXPECT_LT((motionMatrix(M.inverse()) - X.inverse()).norm(), 1e-12);
    const Eigen::Vector3d x = randomVector3(rng);
    EXPECT_LT((M.inverse().actPoint(M.actPoint(x)) - x).norm(), 1e-12);
  }
}

TEST(Spatial, CrossProductsAreDual) {
  std::mt19937 rng(62);
  for (int i = 0; i < 50; ++i) {
    const Vector6Tpl<double> m1 = randomVector6(rng), m2 = randomVector6(rng),
                             f = randomVector6(rng);
    // <m1 x* f, m2> = -<f, m1 x m2>
    EXPECT_NEAR(crossForce(m1, f).dot(m2), -f.dot(crossMotion(m1, m2)), 1e-12);
    EXPECT_LT(crossMotion(m1, m1).norm(), 1e-12);
    const Eigen::Vector3d a = randomVector3(rng), b = randomVector3(rng);
    EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-14);
  }
}

TEST(Spatial, InertiaOperationsMatchTheirMatrices) {
  std::mt19937 rng(63);
  for (int i = 0; i < 50; ++i) {
    const Inertia Y1 = randomInertia(rng), Y2 = randomInertia(rng);
    const Vector6Tpl<double> m = randomVector6(rng);
    EXPECT_LT((Y1 * m - Y1.matrix() * m).norm(), 1e-12);
    EXPECT_LT(((Y1 + Y2).matrix() - Y1.matrix() - Y2.matrix()).norm(), 1e-12);
    const SE3 M = randomSE3(rng);
    const Matrix6Tpl<double> X = motionMatrix(M);
    // Y_A = X^-T Y_B X^-1.
    EXPECT_LT((Y1.se3Action(M).matrix() - X.inverse().transpose() * Y1.matrix() * X.inverse())
                  .norm(),
              1e-10);
    // Kinetic energy 1/2 m^T Y m: 1/2 mass |v_c|^2 + 1/2 w^T I_c w.
    const Eigen::Vector3d w = m.tail<3>(), v_c = m.head<3>() + w.cross(Y1.com);
    EXPECT_NEAR(0.5 * m.dot(Y1 * m), 0.5 * Y1.mass * v_c.squaredNorm() + 0.5 * w.dot(Y1.I_c * w),
                1e-10);
  }
  EXPECT_EQ((Inertia() + Inertia()).mass, 0.0);
}

TEST(Spatial, AxisRotationIsAngleAxis) {
  std::mt19937 rng(64);
  std::uniform_real_distribution<double> angle(-4.0, 4.0);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d axis = randomVector3(rng).normalized();
    const double th = angle(rng);
    EXPECT_LT((axisRotation(axis, th) - Eigen::AngleAxisd(th, axis).toRotationMatrix()).norm(),
              1e-14);
  }
}

}  // namespace
}  // namespace legged_nmpc
