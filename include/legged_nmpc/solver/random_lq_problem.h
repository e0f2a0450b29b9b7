#pragma once
/// @file random_lq_problem.h
/// Seeded random, well-posed LqProblem instances for tests and benchmarks of the QP solvers.
///
/// Well-posed means: [Q S^T; S R] = L L^T / (nx + nu) + eps I (so R > 0 and the stage Hessian is
/// positive definite), A = I + 0.3 G / sqrt(nx) (spectral radius around 1), dense Gaussian B, C,
/// D (full row rank with probability one), offsets and gradients of order one.

#include <Eigen/Core>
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

/// The trot-shaped benchmark problem: N = 67 stages, nx = nu = 24, 14 equality rows per stage
/// (2 stance legs x 3 foot-velocity rows + 2 swing legs x (3 force rows + 1 normal-velocity
/// row)), dense random data. @p seed makes it reproducible.
inline LqProblem makeTrotShapedLqProblem(unsigned seed = 42) {
  constexpr int kHorizon = 67, kNx = 24, kNu = 24, kNc = 14;
  LqProblem problem(LqDimensions::uniform(kHorizon, kNx, kNu, kNc));
  std::mt19937 rng(seed);
  fillRandomLqProblem(std::vector<int>(kHorizon, kNc), rng, &problem);
  return problem;
}

}  // namespace legged_nmpc
