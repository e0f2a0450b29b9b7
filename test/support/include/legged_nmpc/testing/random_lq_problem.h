#pragma once
/// @file random_lq_problem.h
/// Seeded random, well-posed LqProblem instances for tests and benchmarks of the QP solvers.
///
/// Well-posed means: [Q S^T; S R] = L L^T / (nx + nu) + eps I (so R > 0 and the stage Hessian is
/// positive definite), A = I + 0.3 G / sqrt(nx) (spectral radius around 1), dense Gaussian B, C,
/// D (full row rank with probability one), offsets and gradients of order one.

#include <Eigen/Core>
#include <array>
#include <random>
#include <vector>

#include "legged_nmpc/solver/lq_problem.h"

namespace legged_nmpc {

/// Matrix of i.i.d. standard normal entries (rows x cols).
inline Eigen::MatrixXd randomGaussianMatrix(int rows, int cols, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = normal(rng);
  }
  return m;
}

/// Random symmetric positive definite n x n matrix L L^T / n + eps I.
inline Eigen::MatrixXd randomSpdMatrix(int n, double eps, std::mt19937& rng) {
  const Eigen::MatrixXd l = randomGaussianMatrix(n, n, rng);
  return l * l.transpose() / n + eps * Eigen::MatrixXd::Identity(n, n);
}

/// Fills every stage of @p problem with random data; stage k gets nc[k] equality rows
/// (nc.size() == N, nc[k] <= nc_max_k). Deterministic for a given rng state.
inline void fillRandomLqProblem(const std::vector<int>& nc, std::mt19937& rng,
                                LqProblem* problem, double hessian_eps = 0.1) {
  for (int k = 0; k < problem->horizon(); ++k) {
    LqStage& s = problem->stage(k);
    const int nx = s.nx(), nx1 = s.nxNext(), nu = s.nu();
    s.A = Eigen::MatrixXd::Identity(nx1, nx) +
          0.3 / std::sqrt(nx) * randomGaussianMatrix(nx1, nx, rng);
    s.B = randomGaussianMatrix(nx1, nu, rng) / std::sqrt(std::max(nu, 1));
    s.b = randomGaussianMatrix(nx1, 1, rng);
    const Eigen::MatrixXd h = randomSpdMatrix(nx + nu, hessian_eps, rng);
    s.Q = h.topLeftCorner(nx, nx);
    s.S = h.bottomLeftCorner(nu, nx);
    s.R = h.bottomRightCorner(nu, nu);
    s.q = randomGaussianMatrix(nx, 1, rng);
    s.r = randomGaussianMatrix(nu, 1, rng);
    s.setNumConstraints(nc[static_cast<std::size_t>(k)]);
    s.C() = randomGaussianMatrix(s.numConstraints(), nx, rng);
    s.D() = randomGaussianMatrix(s.numConstraints(), nu, rng);
    s.e() = randomGaussianMatrix(s.numConstraints(), 1, rng);
  }
  const int nxn = problem->terminal().Q.rows();
  problem->terminal().Q = randomSpdMatrix(nxn, hessian_eps, rng);
  problem->terminal().q = randomGaussianMatrix(nxn, 1, rng);
  problem->dx0() = randomGaussianMatrix(static_cast<int>(problem->dx0().size()), 1, rng);
}

/// Equality pattern of one legged-robot stage with 4 legs, inputs u = [f (12); v_j (12)] (3
/// force components and 3 joint velocities per leg, leg-major): per stance leg 3 foot-velocity
/// rows, per swing leg 3 "force = 0" rows and 1 normal-velocity row, stacked leg by leg (the
/// layout of ocp/cost/foot_constraints.h). Velocity rows have dense random C and random D on all
/// joint-velocity inputs and zero D on the forces (the full-centroidal model's base twist
/// couples every joint velocity); force rows are unit rows of D with C = 0. Fills C, D, e and
/// sets nc for @p stance (one flag per leg). Requires nu = 24 and nc_max >= 16 - #stance.
inline void fillLeggedConstraintPattern(const std::array<bool, 4>& stance, std::mt19937& rng,
                                        LqStage* stage) {
  int rows = 0;
  for (bool s : stance) rows += s ? 3 : 4;
  stage->setNumConstraints(rows);
  auto C = stage->C();
  auto D = stage->D();
  C.setZero();
  D.setZero();
  stage->e() = randomGaussianMatrix(rows, 1, rng);
  const int nx = stage->nx();
  int row = 0;
  auto velocity_row = [&](int r) {
    C.row(r) = randomGaussianMatrix(1, nx, rng);
    D.row(r).tail(12) = randomGaussianMatrix(1, 12, rng);
  };
  for (int leg = 0; leg < 4; ++leg) {
    if (stance[static_cast<std::size_t>(leg)]) {
      for (int i = 0; i < 3; ++i) velocity_row(row++);
    } else {
      for (int i = 0; i < 3; ++i) D(row++, 3 * leg + i) = 1.0;
      velocity_row(row++);
    }
  }
}

/// The trot-shaped benchmark problem: N = 67 stages, nx = nu = 24, 14 equality rows per stage
/// with the trot's equality pattern (fillLeggedConstraintPattern): LF + RH in stance and RF + LH
/// in swing, swapping every 0.35 s gait phase (23 stages of 15 ms); dense random dynamics and
/// cost. @p seed makes it reproducible.
inline LqProblem makeTrotShapedLqProblem(unsigned seed = 42) {
  constexpr int kHorizon = 67, kNx = 24, kNu = 24, kNc = 14;
  LqProblem problem(LqDimensions::uniform(kHorizon, kNx, kNu, kNc));
  std::mt19937 rng(seed);
  fillRandomLqProblem(std::vector<int>(kHorizon, kNc), rng, &problem);
  for (int k = 0; k < kHorizon; ++k) {
    const bool diagonal_a = (k / 23) % 2 == 0;  // LF + RH in stance
    fillLeggedConstraintPattern({diagonal_a, !diagonal_a, !diagonal_a, diagonal_a}, rng,
                                &problem.stage(k));
  }
  return problem;
}

/// The same problem sizes with dense random D (14 x 24, no structure to exploit): the
/// worst case of the projection.
inline LqProblem makeDenseTrotShapedLqProblem(unsigned seed = 42) {
  constexpr int kHorizon = 67, kNx = 24, kNu = 24, kNc = 14;
  LqProblem problem(LqDimensions::uniform(kHorizon, kNx, kNu, kNc));
  std::mt19937 rng(seed);
  fillRandomLqProblem(std::vector<int>(kHorizon, kNc), rng, &problem);
  return problem;
}

}  // namespace legged_nmpc
