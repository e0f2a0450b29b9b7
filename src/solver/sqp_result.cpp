// Compiled once in the core: SqpResult's bookkeeping and the log row are not on any hot path.
#include "legged_nmpc/solver/sqp_result.h"

#include <algorithm>
#include <cstdio>

namespace legged_nmpc {

void SqpResult::allocate(int n, int nx, int nu, int nc_max, int max_iterations) {
  const auto zeros = [](int count, int size) {
    return std::vector<Eigen::VectorXd>(static_cast<std::size_t>(count),
                                        Eigen::VectorXd::Zero(size));
  };
  time.assign(static_cast<std::size_t>(n + 1), 0.0);
  x = zeros(n + 1, nx);
  u = zeros(n, nu);
  K.assign(static_cast<std::size_t>(n), Eigen::MatrixXd::Zero(nu, nx));
  lambda = zeros(n + 1, nx);
  this->nu = zeros(n, nc_max);
  nc.assign(static_cast<std::size_t>(n), 0);
  statistics.reserve(static_cast<std::size_t>(max_iterations));
}

void SqpResult::zeroMultipliers() {
  for (auto& m : K) m.setZero();
  for (auto& l : lambda) l.setZero();
  for (auto& v : nu) v.setZero();
  std::fill(nc.begin(), nc.end(), 0);
}

void printIterationStats(int iteration, const SqpIterationStats& s) {
  if (iteration == 0) {
    std::printf(
        "%4s %13s %10s %11s %10s %8s %10s %14s %6s %6s %6s %6s %6s %7s\n", "iter", "cost",
        "theta", "dphi", "step_rms", "alpha", "type", "qp", "lq_ms", "prj_ms", "fac_ms",
        "ric_ms", "ls_ms", "ms");
  }
  std::printf(
      "%4d %13.6e %10.3e %11.3e %10.3e %8.5f %10s %14s %6.3f %6.3f %6.3f %6.3f %6.3f %7.3f\n",
      iteration + 1, s.cost, s.constraint_violation, s.directional_derivative, s.step_rms,
      s.alpha, to_string(s.step_type), to_string(s.qp_status), s.lq_approximation_ms,
      s.projection_ms, s.factorization_ms, s.riccati_ms, s.line_search_ms, s.total_ms);
}

}  // namespace legged_nmpc
