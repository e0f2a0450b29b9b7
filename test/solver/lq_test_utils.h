#pragma once
/// @file lq_test_utils.h
/// Shared checks for the QP solver tests: KKT residuals of an LqSolution and relative errors.

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "legged_nmpc/solver/lq_problem.h"
#include "legged_nmpc/solver/lq_solution.h"

namespace legged_nmpc::testing {

/// Infinity norms of the KKT residuals of @p s for @p p (sign convention of lq_solution.h).
struct KktResiduals {
  double stationarity_x = 0.0;  ///< Q x + S^T u + q + A^T lambda' - lambda + C^T nu (and node N).
  double stationarity_u = 0.0;  ///< R u + S x + r + B^T lambda' + D^T nu.
  double dynamics = 0.0;        ///< A x + B u + b - x', and x_0 - dx0.
  double equalities = 0.0;      ///< C x + D u + e.
  double max() const {
    return std::max({stationarity_x, stationarity_u, dynamics, equalities});
  }
};

inline KktResiduals kktResiduals(const LqProblem& p, const LqSolution& s) {
  KktResiduals r;
  auto upd = [](double& acc, const Eigen::VectorXd& v) {
    if (v.size() > 0) acc = std::max(acc, v.cwiseAbs().maxCoeff());
  };
  upd(r.dynamics, s.dx[0] - p.dx0());
  for (int k = 0; k < p.horizon(); ++k) {
    const LqStage& st = p.stage(k);
    const Eigen::VectorXd nu = s.nu[k].head(st.numConstraints());
    upd(r.stationarity_x, st.Q * s.dx[k] + st.S.transpose() * s.du[k] + st.q +
                              st.A.transpose() * s.lambda[k + 1] - s.lambda[k] +
                              st.C().transpose() * nu);
    upd(r.stationarity_u, st.R * s.du[k] + st.S * s.dx[k] + st.r +
                              st.B.transpose() * s.lambda[k + 1] + st.D().transpose() * nu);
    upd(r.dynamics, st.A * s.dx[k] + st.B * s.du[k] + st.b - s.dx[k + 1]);
    upd(r.equalities, st.C() * s.dx[k] + st.D() * s.du[k] + st.e());
  }
  const int n = p.horizon();
  upd(r.stationarity_x, p.terminal().Q * s.dx[n] + p.terminal().q - s.lambda[n]);
  return r;
}

/// ||a - b||_inf / max(1, ||b||_inf).
template <typename A, typename B>
double relativeError(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  if (b.size() == 0) return 0.0;
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

/// Largest relativeError over stages of a vector-of-matrices member.
template <typename M>
double maxRelativeError(const std::vector<M>& a, const std::vector<M>& b) {
  double e = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) e = std::max(e, relativeError(a[k], b[k]));
  return e;
}

/// True if every vector/matrix of the solution is finite.
inline bool allFinite(const LqSolution& s) {
  auto ok = [](const auto& v) {
    for (const auto& x : v) {
      if (!x.allFinite()) return false;
    }
    return true;
  };
  return ok(s.dx) && ok(s.du) && ok(s.lambda) && ok(s.nu) && ok(s.K) && ok(s.k_ff) && ok(s.P) &&
         ok(s.p);
}

}  // namespace legged_nmpc::testing
