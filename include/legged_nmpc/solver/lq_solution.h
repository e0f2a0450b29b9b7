#pragma once
/// @file lq_solution.h
/// Solution of an LqProblem: primal step, multipliers, feedback policy and value function.
///
/// Multiplier convention: the Lagrangian of the LQ problem (lq_problem.h) is
///   L = cost + lambda_0^T (dx0 - dx_0)
///            + sum_k lambda_{k+1}^T (A_k dx_k + B_k du_k + b_k - dx_{k+1})
///            + sum_k nu_k^T (C_k dx_k + D_k du_k + e_k),
/// so that lambda_k = dV_k/d(dx_k) = P_k dx_k + p_k (the costate is the value-function gradient).

#include <Eigen/Core>
#include <vector>

#include "legged_nmpc/solver/lq_problem.h"

namespace legged_nmpc {

/// Preallocated result of a solve; construct it once from the problem's dimensions.
struct LqSolution {
  /// Allocates all members for @p dims (N = dims.horizon()).
  explicit LqSolution(const LqDimensions& dims) : dims_((dims.validate(), dims)) {
    const int n = dims.horizon();
    for (int k = 0; k <= n; ++k) {
      dx.emplace_back(Eigen::VectorXd::Zero(dims.nx[k]));
      lambda.emplace_back(Eigen::VectorXd::Zero(dims.nx[k]));
      P.emplace_back(Eigen::MatrixXd::Zero(dims.nx[k], dims.nx[k]));
      p.emplace_back(Eigen::VectorXd::Zero(dims.nx[k]));
    }
    value_constant.assign(static_cast<std::size_t>(n + 1), 0.0);
    for (int k = 0; k < n; ++k) {
      du.emplace_back(Eigen::VectorXd::Zero(dims.nu[k]));
      nu.emplace_back(Eigen::VectorXd::Zero(dims.nc_max[k]));
      K.emplace_back(Eigen::MatrixXd::Zero(dims.nu[k], dims.nx[k]));
      k_ff.emplace_back(Eigen::VectorXd::Zero(dims.nu[k]));
    }
    nc.assign(static_cast<std::size_t>(n), 0);
  }

  std::vector<Eigen::VectorXd> dx;      ///< N+1 state steps, dx[k] in R^{nx_k}.
  std::vector<Eigen::VectorXd> du;      ///< N input steps, du[k] in R^{nu_k}.
  std::vector<Eigen::VectorXd> lambda;  ///< N+1 costates, lambda[k] in R^{nx_k}.
  /// N equality multipliers, nu[k] in R^{nc_max_k}; only the first nc[k] entries are meaningful
  /// (the rest are zero). Use equalityMultipliers(k) for the active part.
  std::vector<Eigen::VectorXd> nu;
  std::vector<int> nc;  ///< Active equality rows nc_k of the solved problem (N entries).
  /// N feedback gains in the ORIGINAL input space, K[k] is nu_k x nx_k: the optimal input of
  /// the (constrained) tail problem from node k is du_k = K[k] dx_k + k_ff[k] for any dx_k.
  std::vector<Eigen::MatrixXd> K;
  std::vector<Eigen::VectorXd> k_ff;  ///< N feedforward terms, k_ff[k] in R^{nu_k}.
  /// Value function V_k(dx) = 1/2 dx^T P[k] dx + p[k]^T dx + value_constant[k] (N+1 entries):
  /// the optimal cost-to-go of the tail problem from node k. P[k] is nx_k x nx_k.
  std::vector<Eigen::MatrixXd> P;
  std::vector<Eigen::VectorXd> p;        ///< N+1 value-function gradients at dx = 0, R^{nx_k}.
  std::vector<double> value_constant;    ///< N+1 value-function constants.

  /// Active equality multipliers of stage k (nc_k entries).
  Eigen::VectorBlock<const Eigen::VectorXd> equalityMultipliers(int k) const {
    return nu[static_cast<std::size_t>(k)].head(nc[static_cast<std::size_t>(k)]);
  }
  /// Optimal objective of the solved problem, V_0(dx0).
  double objective() const {
    return 0.5 * dx[0].dot(P[0] * dx[0]) + p[0].dot(dx[0]) + value_constant[0];
  }
  /// The dimensions this solution was built for.
  const LqDimensions& dimensions() const { return dims_; }

  /// Sets every entry to zero (used on failure so that no NaN escapes). No allocation.
  void setZero() {
    for (auto& v : dx) v.setZero();
    for (auto& v : du) v.setZero();
    for (auto& v : lambda) v.setZero();
    for (auto& v : nu) v.setZero();
    for (auto& m : K) m.setZero();
    for (auto& v : k_ff) v.setZero();
    for (auto& m : P) m.setZero();
    for (auto& v : p) v.setZero();
    for (auto& c : value_constant) c = 0.0;
  }

 private:
  LqDimensions dims_;
};

}  // namespace legged_nmpc
