#include "legged_nmpc/solver/rk4.h"

#include <gtest/gtest.h>

#include <random>

#include "allocation_counter.h"

namespace legged_nmpc {
namespace {

// A smooth nonlinear 4-state, 2-input system whose df/ds rows 0 and 3 are structurally zero
// (like d/dt v_com and d/dt q_j of the centroidal model): x0' = u0, x3' = u1 * u0.
struct ToyDynamics {
  using S = Eigen::Matrix<double, 4, 1>;
  using U = Eigen::Matrix<double, 2, 1>;
  void flowMap(const S& s, const U& u, S* f) const {
    (*f)(0) = u(0);
    (*f)(1) = std::sin(s(2)) * s(0) + u(1) * s(3);
    (*f)(2) = s(1) * s(1) - 0.3 * std::cos(s(0) + u(0));
    (*f)(3) = u(1) * u(0);
  }
  void linearize(const S& s, const U& u, S* f, Eigen::Matrix<double, 4, 4>* A,
                 Eigen::Matrix<double, 4, 2>* B) const {
    flowMap(s, u, f);
    A->setZero();
    B->setZero();
    (*B)(0, 0) = 1.0;
    (*A)(1, 0) = std::sin(s(2));
    (*A)(1, 2) = std::cos(s(2)) * s(0);
    (*A)(1, 3) = u(1);
    (*B)(1, 1) = s(3);
    (*A)(2, 1) = 2.0 * s(1);
    (*A)(2, 0) = 0.3 * std::sin(s(0) + u(0));
    (*B)(2, 0) = 0.3 * std::sin(s(0) + u(0));
    (*B)(3, 0) = u(1);
    (*B)(3, 1) = u(0);
  }
};

TEST(Rk4, SensitivitiesMatchCentralFiniteDifferences) {
  ToyDynamics dyn;
  Rk4Integrator<4, 2> rk4;
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    ToyDynamics::S s(n(rng), n(rng), n(rng), n(rng));
    ToyDynamics::U u(n(rng), n(rng));
    const double dt = 0.015;
    ToyDynamics::S s_next, s_plain;
    Eigen::Matrix<double, 4, 4> A;
    Eigen::Matrix<double, 4, 2> B;
    rk4.stepWithSensitivities(dyn, s, u, dt, &s_next, &A, &B);
    rk4.step(dyn, s, u, dt, &s_plain);
    EXPECT_LT((s_next - s_plain).norm(), 1e-15);
    const double h = 1e-6;
    for (int i = 0; i < 4; ++i) {
      ToyDynamics::S sp = s, sm = s, fp, fm;
      sp(i) += h;
      sm(i) -= h;
      rk4.step(dyn, sp, u, dt, &fp);
      rk4.step(dyn, sm, u, dt, &fm);
      const ToyDynamics::S fd = (fp - fm) / (2 * h);
      EXPECT_LT((A.col(i) - fd).norm(), 1e-6 * (1.0 + fd.norm())) << "column " << i;
    }
    for (int i = 0; i < 2; ++i) {
      ToyDynamics::U up = u, um = u;
      ToyDynamics::S fp, fm;
      up(i) += h;
      um(i) -= h;
      rk4.step(dyn, s, up, dt, &fp);
      rk4.step(dyn, s, um, dt, &fm);
      const ToyDynamics::S fd = (fp - fm) / (2 * h);
      EXPECT_LT((B.col(i) - fd).norm(), 1e-6 * (1.0 + fd.norm())) << "column " << i;
    }
  }
}

TEST(Rk4, RowRestrictedProductsGiveTheSameResult) {
  ToyDynamics dyn;
  Rk4Integrator<4, 2> dense;
  Rk4Integrator<4, 2, 1, 2> sparse;  // df/ds rows 1..2 only
  std::mt19937 rng(8);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    ToyDynamics::S s(n(rng), n(rng), n(rng), n(rng));
    ToyDynamics::U u(n(rng), n(rng));
    ToyDynamics::S x1, x2;
    Eigen::Matrix<double, 4, 4> A1, A2;
    Eigen::Matrix<double, 4, 2> B1, B2;
    dense.stepWithSensitivities(dyn, s, u, 0.02, &x1, &A1, &B1);
    sparse.stepWithSensitivities(dyn, s, u, 0.02, &x2, &A2, &B2);
    EXPECT_LT((x1 - x2).norm(), 1e-15);
    EXPECT_LT((A1 - A2).norm(), 1e-14);
    EXPECT_LT((B1 - B2).norm(), 1e-14);
  }
}

// For s' = lambda s the RK4 step is exactly the 4th-order Taylor polynomial of exp(lambda dt).
struct Linear1D {
  double lambda;
  using S = Eigen::Matrix<double, 1, 1>;
  using U = Eigen::Matrix<double, 1, 1>;
  void flowMap(const S& s, const U& u, S* f) const { (*f)(0) = lambda * s(0) + u(0); }
  void linearize(const S& s, const U& u, S* f, Eigen::Matrix<double, 1, 1>* A,
                 Eigen::Matrix<double, 1, 1>* B) const {
    flowMap(s, u, f);
    (*A)(0, 0) = lambda;
    (*B)(0, 0) = 1.0;
  }
};

TEST(Rk4, LinearScalarStepIsTheFourthOrderTaylorPolynomial) {
  Linear1D dyn{-2.5};
  Rk4Integrator<1, 1> rk4;
  const double dt = 0.1, z = dyn.lambda * dt;
  const double amplification = 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24;
  Linear1D::S s, s_next;
  s(0) = 1.3;
  Linear1D::U u = Linear1D::U::Zero();
  Eigen::Matrix<double, 1, 1> A, B;
  rk4.stepWithSensitivities(dyn, s, u, dt, &s_next, &A, &B);
  EXPECT_NEAR(s_next(0), amplification * 1.3, 1e-15);
  EXPECT_NEAR(A(0, 0), amplification, 1e-15);
  // Constant input: B = dt (1 + z/2 + z^2/6 + z^3/24).
  EXPECT_NEAR(B(0, 0), dt * (1 + z / 2 + z * z / 6 + z * z * z / 24), 1e-15);
}

TEST(Rk4, StepsAllocateNothing) {
  ToyDynamics dyn;
  Rk4Integrator<4, 2, 1, 2> rk4;
  ToyDynamics::S s = ToyDynamics::S::Constant(0.3), x;
  ToyDynamics::U u = ToyDynamics::U::Constant(0.2);
  Eigen::Matrix<double, 4, 4> A;
  Eigen::Matrix<double, 4, 2> B;
  testing::AllocationCounter counter;
  rk4.stepWithSensitivities(dyn, s, u, 0.015, &x, &A, &B);
  rk4.step(dyn, s, u, 0.015, &x);
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace legged_nmpc
