#include "legged_nmpc/ocp/cost/friction_cone.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "legged_nmpc/common/config.h"

namespace legged_nmpc {
namespace {

// Central-difference gradient of a scalar function of f.
Eigen::Vector3d fdGradient(const std::function<double(const Eigen::Vector3d&)>& fn,
                           const Eigen::Vector3d& f) {
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(f(i)));
    Eigen::Vector3d p = f, m = f;
    p(i) += h;
    m(i) -= h;
    g(i) = (fn(p) - fn(m)) / (2 * h);
  }
  return g;
}

// Central-difference Jacobian of a 3-vector function of f.
Eigen::Matrix3d fdJacobian(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& fn,
                           const Eigen::Vector3d& f) {
  Eigen::Matrix3d J;
  for (int i = 0; i < 3; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(f(i)));
    Eigen::Vector3d p = f, m = f;
    p(i) += h;
    m(i) -= h;
    J.col(i) = (fn(p) - fn(m)) / (2 * h);
  }
  return J;
}

// Relative error ‖a − b‖∞ / max(1, ‖b‖∞).
template <typename A, typename B>
double relError(const A& a, const B& b) {
  return (a - b).template lpNorm<Eigen::Infinity>() /
         std::max(1.0, b.template lpNorm<Eigen::Infinity>());
}

// Random forces: in the cone, near its boundary (the barrier's quadratic branch) and outside.
std::vector<Eigen::Vector3d> randomForces(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> tangential(-150.0, 150.0);
  std::uniform_real_distribution<double> normal(-20.0, 400.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) out.emplace_back(tangential(rng), tangential(rng), normal(rng));
  out.emplace_back(0.0, 0.0, 127.8);  // standing: m g / 4
  out.emplace_back(0.0, 0.0, 0.0);    // swing-like zero force: ε keeps h smooth here
  return out;
}

TEST(FrictionCone, DefaultsAreTheReferenceValues) {
  const FrictionCone cone;
  EXPECT_EQ(cone.friction_coefficient(), 0.5);
  EXPECT_EQ(cone.regularization(), 25.0);
  EXPECT_EQ(cone.barrier().mu(), 0.1);
  EXPECT_EQ(cone.barrier().delta(), 5.0);
}

TEST(FrictionCone, Values) {
  const FrictionCone cone;
  // Standing foot: h = 0.5 · 127.8 − 5.
  EXPECT_DOUBLE_EQ(cone.value(Eigen::Vector3d(0, 0, 127.8)), 0.5 * 127.8 - 5.0);
  // f_xy = (30, 40): |f_xy|² = 2500, h = 0.5 f_z − sqrt(2525).
  EXPECT_DOUBLE_EQ(cone.value(Eigen::Vector3d(30, 40, 200)), 100.0 - std::sqrt(2525.0));
  // The margin of ε: with no tangential force, h ≥ 0 needs f_z ≥ sqrt(ε)/μ_c = 10 N.
  EXPECT_NEAR(cone.value(Eigen::Vector3d(0, 0, 10.0)), 0.0, 1e-15);
  EXPECT_LT(cone.value(Eigen::Vector3d(60, 0, 100.0)), 0.0);  // outside the cone
  EXPECT_DOUBLE_EQ(cone.barrierValue(Eigen::Vector3d(0, 0, 127.8)),
                   cone.barrier().value(0.5 * 127.8 - 5.0));
}

TEST(FrictionCone, GradientAndHessianMatchFiniteDifferences) {
  const FrictionCone cone;
  for (const Eigen::Vector3d& f : randomForces(300, 17)) {
    const Eigen::Vector3d g_fd =
        fdGradient([&](const Eigen::Vector3d& x) { return cone.value(x); }, f);
    EXPECT_LE(relError(cone.gradient(f), g_fd), 1e-6) << f.transpose();
    const Eigen::Matrix3d H_fd =
        fdJacobian([&](const Eigen::Vector3d& x) { return cone.gradient(x); }, f);
    EXPECT_LE(relError(cone.hessian(f), H_fd), 1e-6) << f.transpose();
    // h is concave: ∇²h ⪯ 0.
    const Eigen::Vector3d eig =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cone.hessian(f)).eigenvalues();
    EXPECT_LE(eig.maxCoeff(), 1e-15) << f.transpose();
  }
}

TEST(FrictionCone, BarrierModelMatchesFiniteDifferences) {
  const FrictionCone cone;
  for (const Eigen::Vector3d& f : randomForces(300, 23)) {
    const double h = cone.value(f);
    // B is only C²: keep the finite-difference stencil off δ.
    if (std::abs(h - cone.barrier().delta()) < 1e-3) continue;
    const ForceQuadraticModel exact = cone.barrierModel(f, BarrierCurvature::kExact);
    EXPECT_DOUBLE_EQ(exact.value, cone.barrierValue(f));
    const Eigen::Vector3d g_fd =
        fdGradient([&](const Eigen::Vector3d& x) { return cone.barrierValue(x); }, f);
    EXPECT_LE(relError(exact.gradient, g_fd), 1e-6) << f.transpose();
    // The exact model's Hessian is the true Hessian of B(h(f)).
    const Eigen::Matrix3d H_fd = fdJacobian(
        [&](const Eigen::Vector3d& x) {
          return Eigen::Vector3d(cone.barrierModel(x, BarrierCurvature::kExact).gradient);
        },
        f);
    EXPECT_LE(relError(exact.hessian, H_fd), 1e-6) << f.transpose();
    // Gauss-Newton (eq. 23): B''(h) ∇h ∇hᵀ, the same value and gradient.
    const ForceQuadraticModel gn = cone.barrierModel(f);
    EXPECT_EQ(gn.value, exact.value);
    EXPECT_EQ(gn.gradient, exact.gradient);
    const Eigen::Vector3d dh = cone.gradient(f);
    const Eigen::Matrix3d gn_expected = cone.barrier().secondDerivative(h) * dh * dh.transpose();
    EXPECT_LE(relError(gn.hessian, gn_expected), 1e-14);
  }
}

TEST(FrictionCone, CurvaturesArePositiveSemidefinite) {
  const FrictionCone cone;
  for (const Eigen::Vector3d& f : randomForces(500, 29)) {
    for (const BarrierCurvature curvature :
         {BarrierCurvature::kGaussNewton, BarrierCurvature::kExact}) {
      const Eigen::Matrix3d H = cone.barrierModel(f, curvature).hessian;
      EXPECT_LE((H - H.transpose()).norm(), 1e-15);
      const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(H).eigenvalues();
      EXPECT_GE(eig.minCoeff(), -1e-12 * std::max(1.0, eig.maxCoeff())) << f.transpose();
    }
    // The exact Hessian dominates Gauss-Newton (it adds B'·∇²h ⪰ 0).
    const Eigen::Matrix3d diff = cone.barrierModel(f, BarrierCurvature::kExact).hessian -
                                 cone.barrierModel(f, BarrierCurvature::kGaussNewton).hessian;
    const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(diff).eigenvalues();
    EXPECT_GE(eig.minCoeff(), -1e-12) << f.transpose();
  }
}

TEST(FrictionCone, BarrierPushesForcesIntoTheCone) {
  const FrictionCone cone;
  // Outside the cone (too much tangential force): the descent direction −∇φ reduces |f_x| and
  // raises f_z.
  const ForceQuadraticModel m = cone.barrierModel(Eigen::Vector3d(80, 0, 100));
  EXPECT_GT(m.gradient.x(), 0.0);
  EXPECT_LT(m.gradient.z(), 0.0);
}

TEST(NormalForceBounds, ModelMatchesFiniteDifferences) {
  const NormalForceBounds bounds(0.0, 10.0 * 52.13 * 9.81);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> fz(-50.0, 6000.0);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d f(3.0, -2.0, fz(rng));
    const ForceQuadraticModel m = bounds.barrierModel(f);
    EXPECT_DOUBLE_EQ(m.value, bounds.barrierValue(f));
    const Eigen::Vector3d g_fd =
        fdGradient([&](const Eigen::Vector3d& x) { return bounds.barrierValue(x); }, f);
    EXPECT_LE(relError(m.gradient, g_fd), 1e-6) << f.transpose();
    const Eigen::Matrix3d H_fd = fdJacobian(
        [&](const Eigen::Vector3d& x) { return Eigen::Vector3d(bounds.barrierModel(x).gradient); },
        f);
    EXPECT_LE(relError(m.hessian, H_fd), 1e-6) << f.transpose();
    EXPECT_GT(m.hessian(2, 2), 0.0);
    EXPECT_EQ(m.hessian(0, 0), 0.0);
  }
  // Only a lower bound.
  const NormalForceBounds lower(0.0, std::numeric_limits<double>::infinity());
  const RelaxedBarrier barrier;
  EXPECT_DOUBLE_EQ(lower.barrierValue(Eigen::Vector3d(0, 0, 7.0)), barrier.value(7.0));
  EXPECT_THROW(NormalForceBounds(5.0, 5.0), std::invalid_argument);
}

TEST(FrictionCone, RejectsBadParametersAndLoadsStrictly) {
  EXPECT_THROW(FrictionCone({0.0, 25.0}), std::invalid_argument);
  EXPECT_THROW(FrictionCone({0.5, 0.0}), std::invalid_argument);
  const ConfigNode root = ConfigNode::loadString(
      "friction_cone: {friction_coefficient: 0.7, regularization: 16}", "task.yaml");
  const FrictionConeSettings s = loadFrictionConeSettings(root.child("friction_cone"));
  EXPECT_EQ(s.friction_coefficient, 0.7);
  EXPECT_EQ(s.regularization, 16.0);
  try {
    loadFrictionConeSettings(
        ConfigNode::loadString("friction_cone: {friction_coefficient: 0.7}", "task.yaml")
            .child("friction_cone"));
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("task.yaml: key 'friction_cone.regularization': missing"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(loadFrictionConeSettings(
                   ConfigNode::loadString(
                       "friction_cone: {friction_coefficient: -1, regularization: 16}", "t.yaml")
                       .child("friction_cone")),
               ConfigError);
}

}  // namespace
}  // namespace legged_nmpc
