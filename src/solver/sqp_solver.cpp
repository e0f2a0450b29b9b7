// Compiled once in the core: SqpSolver is not a template, nothing gains from inlining it into
// callers.
#include "legged_nmpc/solver/sqp_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "legged_nmpc/common/check.h"

namespace legged_nmpc {
namespace {

using Clock = std::chrono::steady_clock;

double milliseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
double millisecondsSince(Clock::time_point a) { return milliseconds(a, Clock::now()); }
bool isFinite(const Merit& m) { return std::isfinite(m.cost) && std::isfinite(m.violation); }

}  // namespace

SqpSolver::SqpSolver(const ShootingProblem& problem, const SqpSettings& settings)
    : problem_(problem),
      settings_((settings.validate(), settings)),
      n_(problem.horizon()),
      nx_(problem.stateDim()),
      nu_(problem.inputDim()),
      nc_max_(problem.maxEqualityConstraints()),
      dims_(LqDimensions::uniform(n_, nx_, nu_, nc_max_)),
      lq_(dims_),
      solution_(dims_),
      pool_(settings.num_threads),
      lq_solver_(problem, dims_, pool_) {
  result_.allocate(n_, nx_, nu_, nc_max_, settings_.max_iterations);
  x_ = result_.x;
  x_trial_ = x_;
  u_ = result_.u;
  u_trial_ = u_;
  x_hat_ = Eigen::VectorXd::Zero(nx_);
  evaluation_.resize(static_cast<std::size_t>(n_ + 1));
  evaluation_trial_.resize(static_cast<std::size_t>(n_ + 1));
  ok_.assign(static_cast<std::size_t>(n_ + 1), 0);
  dt_.assign(static_cast<std::size_t>(n_), 0.0);
  num_variables_ = static_cast<double>((n_ + 1) * nx_ + n_ * nu_);
}

const SqpResult& SqpSolver::solve(const Eigen::VectorXd& x0,
                                  const std::vector<Eigen::VectorXd>& x_guess,
                                  const std::vector<Eigen::VectorXd>& u_guess,
                                  int max_iterations) {
  checkArguments(x0, x_guess, u_guess, max_iterations);
  const auto solve_start = Clock::now();
  result_.statistics.clear();
  result_.iterations = 0;

  bool finite = x0.allFinite();
  for (const auto& x : x_guess) finite = finite && x.allFinite();
  for (const auto& u : u_guess) finite = finite && u.allFinite();
  for (int k = 0; k <= n_; ++k) result_.time[static_cast<std::size_t>(k)] = problem_.nodeTime(k);
  for (int k = 0; k < n_; ++k) {
    const double dt = result_.time[static_cast<std::size_t>(k) + 1] -
                      result_.time[static_cast<std::size_t>(k)];
    dt_[static_cast<std::size_t>(k)] = dt;
    finite = finite && std::isfinite(dt) && dt > 0.0;
  }
  if (!finite) {
    finishWithoutIterate();
    result_.total_ms = millisecondsSince(solve_start);
    return result_;
  }
  x_hat_ = x0;
  std::copy(x_guess.begin(), x_guess.end(), x_.begin());  // equal sizes: no allocation
  std::copy(u_guess.begin(), u_guess.end(), u_.begin());

  Merit merit{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  SqpStatus status = SqpStatus::kMaxIterations;
  QpStatus last_qp = QpStatus::kInvalidDimensions;  // "no QP solved yet"
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    SqpIterationStats stats;
    const auto t0 = Clock::now();
    // Steps 1-2: LQ approximation and QP. The feedback gains (a nu x nu x nx product per
    // stage) are only needed from the last QP: computed in the last allowed iteration, or
    // afterwards (finish()) if the solve ends earlier.
    gains_computed_ = settings_.use_feedback_policy && iteration + 1 == max_iterations;
    const PipelinedLqSolver::Outcome lq_step = lq_solver_.solve(
        x_hat_, x_, u_, gains_computed_, &lq_, &solution_, &evaluation_, &stats);
    if (lq_step.approximated) merit = meritOf(evaluation_, x_[0]);
    const auto t3 = Clock::now();
    if (!lq_step.approximated || !isFinite(merit)) {
      // The failed section has overwritten part of the last QP's LQ data and factors: no
      // gains or multipliers can be recovered from them (finish() zeroes them).
      status = SqpStatus::kNumericalFailure;
      last_qp = QpStatus::kNumericalFailure;
      break;
    }
    stats.cost = merit.cost;
    stats.constraint_violation = merit.violation;
    const QpStatus qp = lq_step.qp;
    stats.qp_status = qp;
    last_qp = qp;
    if (!hasSolution(qp)) {
      stats.cost_after = merit.cost;
      stats.constraint_violation_after = merit.violation;
      stats.total_ms = milliseconds(t0, t3);
      result_.statistics.push_back(stats);
      if (settings_.verbose) printIterationStats(iteration, stats);
      status = qp == QpStatus::kNumericalFailure ? SqpStatus::kNumericalFailure
                                                 : SqpStatus::kQpFailed;
      break;
    }

    // Step 3: filter line search.
    stats.directional_derivative = directionalDerivative();
    stats.qp_step_rms = stepRms();
    const FilterLineSearchResult ls = filterLineSearch(
        settings_.line_search, merit, stats.directional_derivative, stats.qp_step_rms,
        settings_.delta_tol, [this](double alpha, Merit* trial) {
          return evaluateTrial(alpha, trial);
        });
    const auto t4 = Clock::now();
    stats.line_search_ms = milliseconds(t3, t4);
    stats.total_ms = milliseconds(t0, t4);
    stats.line_search_trials = ls.trials;
    stats.step_type = ls.type;
    stats.alpha = ls.alpha;
    stats.step_rms = ls.alpha * stats.qp_step_rms;
    stats.cost_after = ls.merit.cost;
    stats.constraint_violation_after = ls.merit.violation;
    result_.statistics.push_back(stats);
    if (settings_.verbose) printIterationStats(iteration, stats);

    if (!ls.accepted) {
      // The iterate is kept. A QP step below the tolerance means it is already stationary.
      status = stats.qp_step_rms < settings_.delta_tol ? SqpStatus::kConverged
                                                       : SqpStatus::kLineSearchFailed;
      break;
    }
    // The line search returns as soon as a trial point is accepted, so the accepted point is
    // the last one evaluated: adopt it (swapping buffers of equal sizes, no copy).
    std::swap(x_, x_trial_);
    std::swap(u_, u_trial_);
    // Step 4: convergence.
    const Merit previous = merit;
    merit = ls.merit;
    if (stats.step_rms < settings_.delta_tol ||
        (std::abs(merit.cost - previous.cost) < settings_.cost_tol &&
         merit.violation < settings_.line_search.g_min)) {
      status = SqpStatus::kConverged;
      break;
    }
  }
  finish(status, merit, last_qp);
  result_.total_ms = millisecondsSince(solve_start);
  return result_;
}

void SqpSolver::checkArguments(const Eigen::VectorXd& x0,
                               const std::vector<Eigen::VectorXd>& x_guess,
                               const std::vector<Eigen::VectorXd>& u_guess,
                               int max_iterations) const {
  if (max_iterations < 1 || max_iterations > settings_.max_iterations) {
    throw std::invalid_argument("SqpSolver::solve: max_iterations is " +
                                std::to_string(max_iterations) + ", expected 1.." +
                                std::to_string(settings_.max_iterations) +
                                " (settings.max_iterations sizes the buffers)");
  }
  checkSize("SqpSolver::solve: x0", static_cast<long>(x0.size()), nx_, "nx of the problem");
  checkSize("SqpSolver::solve: x_guess", static_cast<long>(x_guess.size()), n_ + 1,
            "N+1 state nodes");
  checkSize("SqpSolver::solve: u_guess", static_cast<long>(u_guess.size()), n_,
            "N inputs");
  auto checkEach = [](const char* name, const std::vector<Eigen::VectorXd>& v, int size,
                      const char* hint) {
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (v[k].size() == size) continue;
      const std::string what = "SqpSolver::solve: " + std::string(name) + "[" +
                               std::to_string(k) + "]";
      checkSize(what.c_str(), static_cast<long>(v[k].size()), size, hint);
    }
  };
  checkEach("x_guess", x_guess, nx_, "nx");
  checkEach("u_guess", u_guess, nu_, "nu");
}

// θ and φ of per-node evaluations; x_first is the node-0 state they were evaluated at.
Merit SqpSolver::meritOf(const std::vector<StageEvaluation>& eval,
                         const Eigen::VectorXd& x_first) const {
  Merit m;
  double violation_sq = (x_hat_ - x_first).squaredNorm();
  for (int k = 0; k < n_; ++k) {
    const StageEvaluation& e = eval[static_cast<std::size_t>(k)];
    m.cost += e.cost;
    violation_sq += dt_[static_cast<std::size_t>(k)] * (e.dynamics_defect_sq + e.equality_sq);
  }
  m.cost += eval[static_cast<std::size_t>(n_)].cost;
  m.violation = std::sqrt(violation_sq);
  return m;
}

// Merit of (x_, u_) + alpha (dx, du) into x_trial_, u_trial_.
bool SqpSolver::evaluateTrial(double alpha, Merit* trial) {
  for (std::size_t i = 0; i < x_.size(); ++i) x_trial_[i] = x_[i] + alpha * solution_.dx[i];
  for (std::size_t i = 0; i < u_.size(); ++i) u_trial_[i] = u_[i] + alpha * solution_.du[i];
  pool_.parallelFor(n_ + 1, [this](int begin, int end, int thread) {
    ShootingWorkspace& ws = lq_solver_.workspace(thread);
    for (int k = begin; k < end; ++k) {
      const auto i = static_cast<std::size_t>(k);
      evaluation_trial_[i] = StageEvaluation{};
      const bool ok = k < n_ ? problem_.evaluateStage(k, x_trial_[i], u_trial_[i],
                                                      x_trial_[i + 1], ws, &evaluation_trial_[i])
                             : problem_.evaluateTerminal(x_trial_[i], ws, &evaluation_trial_[i]);
      ok_[i] = ok ? 1 : 0;
    }
  });
  for (const char ok : ok_) {
    if (ok == 0) return false;
  }
  *trial = meritOf(evaluation_trial_, x_trial_[0]);
  return isFinite(*trial);
}

double SqpSolver::directionalDerivative() const {
  double d = 0.0;
  for (int k = 0; k < n_; ++k) {
    const LqStage& s = lq_.stage(k);
    d += s.q.dot(solution_.dx[static_cast<std::size_t>(k)]) +
         s.r.dot(solution_.du[static_cast<std::size_t>(k)]);
  }
  return d + lq_.terminal().q.dot(solution_.dx[static_cast<std::size_t>(n_)]);
}

double SqpSolver::stepRms() const {
  double sum = 0.0;
  for (const auto& v : solution_.dx) sum += v.squaredNorm();
  for (const auto& v : solution_.du) sum += v.squaredNorm();
  return std::sqrt(sum / num_variables_);
}

void SqpSolver::finish(SqpStatus status, const Merit& merit, QpStatus last_qp) {
  result_.status = status;
  result_.iterations = static_cast<int>(result_.statistics.size());
  result_.cost = merit.cost;
  result_.constraint_violation = merit.violation;
  std::copy(x_.begin(), x_.end(), result_.x.begin());
  std::copy(u_.begin(), u_.end(), result_.u.begin());
  if (hasSolution(last_qp) && settings_.use_feedback_policy && !gains_computed_) {
    // Same LQ data and Riccati factors as that QP (the line search touches neither).
    if (lq_solver_.computeFeedbackGains(lq_, &solution_) != QpStatus::kSuccess) {
      last_qp = QpStatus::kNumericalFailure;
    }
  }
  if (hasSolution(last_qp)) {
    // Swapping hands the QP's buffers to the result without copying; the solver's buffers
    // (same sizes) are overwritten by the next QP.
    // Without a feedback policy result_.K stays the zeros it was built with (no swap, no
    // per-iteration memset of N gains).
    if (settings_.use_feedback_policy) std::swap(result_.K, solution_.K);
    std::swap(result_.lambda, solution_.lambda);
    std::swap(result_.nu, solution_.nu);
    std::copy(solution_.nc.begin(), solution_.nc.end(), result_.nc.begin());
  } else {
    result_.zeroMultipliers();
  }
}

// Non-finite input: there is no finite iterate to return.
void SqpSolver::finishWithoutIterate() {
  result_.status = SqpStatus::kNumericalFailure;
  result_.iterations = 0;
  result_.cost = std::numeric_limits<double>::infinity();
  result_.constraint_violation = std::numeric_limits<double>::infinity();
  for (auto& x : result_.x) x.setZero();
  for (auto& u : result_.u) u.setZero();
  result_.zeroMultipliers();
}

}  // namespace legged_nmpc
