// Compiled once in the core: SqpSolver is not a template, nothing gains from inlining it into
// callers.
#include "legged_nmpc/solver/sqp_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>
#include <utility>

#include "legged_nmpc/common/check.h"

namespace legged_nmpc {

SqpSolver::SqpSolver(const ShootingProblem& problem, const SqpSettings& settings)
    : problem_(problem),
      settings_((settings.validate(), settings)),
      line_search_settings_(settings.lineSearch()),
      n_(problem.horizon()),
      nx_(problem.stateDim()),
      nu_(problem.inputDim()),
      nc_max_(problem.maxEqualityConstraints()),
      dims_(LqDimensions::uniform(n_, nx_, nu_, nc_max_)),
      lq_(dims_),
      qp_(dims_, riccatiSettings(settings)),
      solution_(dims_),
      pool_(settings.num_threads) {
  for (int t = 0; t < settings_.num_threads; ++t) {
    projection_scratch_.push_back(qp_.makeProjectionScratch());
    recovery_scratch_.push_back(qp_.makeRecoveryScratch());
    workspaces_.push_back(problem_.makeWorkspace());
    if (workspaces_.back() == nullptr) {
      throw std::invalid_argument("SqpSolver: problem.makeWorkspace() returned null");
    }
  }
  auto zeros = [](int count, int size) {
    return std::vector<Eigen::VectorXd>(static_cast<std::size_t>(count),
                                        Eigen::VectorXd::Zero(size));
  };
  x_ = zeros(n_ + 1, nx_);
  x_trial_ = x_;
  u_ = zeros(n_, nu_);
  u_trial_ = u_;
  x_hat_ = Eigen::VectorXd::Zero(nx_);
  evaluation_.resize(static_cast<std::size_t>(n_ + 1));
  evaluation_trial_.resize(static_cast<std::size_t>(n_ + 1));
  ok_.assign(static_cast<std::size_t>(n_ + 1), 0);
  projection_status_.assign(static_cast<std::size_t>(n_), QpStatus::kSuccess);
  ready_ = std::vector<std::atomic<int>>(static_cast<std::size_t>(n_));
  claimed_ = std::vector<std::atomic<int>>(static_cast<std::size_t>(n_));
  recovery_status_.assign(static_cast<std::size_t>(n_), QpStatus::kSuccess);
  lq_seconds_.assign(static_cast<std::size_t>(settings_.num_threads), 0.0);
  projection_seconds_ = lq_seconds_;
  dt_.assign(static_cast<std::size_t>(n_), 0.0);
  result_.time.assign(static_cast<std::size_t>(n_ + 1), 0.0);
  result_.x = x_;
  result_.u = u_;
  result_.K.assign(static_cast<std::size_t>(n_), Eigen::MatrixXd::Zero(nu_, nx_));
  result_.lambda = zeros(n_ + 1, nx_);
  result_.nu = zeros(n_, nc_max_);
  result_.nc.assign(static_cast<std::size_t>(n_), 0);
  result_.statistics.reserve(static_cast<std::size_t>(settings_.max_iterations));
  num_variables_ = static_cast<double>((n_ + 1) * nx_ + n_ * nu_);
}

const SqpResult& SqpSolver::solve(const Eigen::VectorXd& x0,
                                  const std::vector<Eigen::VectorXd>& x_guess,
                                  const std::vector<Eigen::VectorXd>& u_guess) {
  checkArguments(x0, x_guess, u_guess);
  const auto solve_start = Clock::now();
  result_.statistics.clear();
  result_.iterations = 0;

  bool finite = x0.allFinite();
  for (const auto& x : x_guess) finite = finite && x.allFinite();
  for (const auto& u : u_guess) finite = finite && u.allFinite();
  for (int k = 0; k <= n_; ++k) {
    result_.time[static_cast<std::size_t>(k)] = problem_.nodeTime(k);
  }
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
  for (int iteration = 0; iteration < settings_.max_iterations; ++iteration) {
    SqpIterationStats stats;
    const auto t0 = Clock::now();
    // The feedback gains (a nu x nu x nx product per stage) are only needed from the last QP:
    // computed in the last allowed iteration, or afterwards if the solve ends earlier.
    gains_computed_ = settings_.use_feedback_policy && iteration + 1 == settings_.max_iterations;
    qp_.setComputeFeedbackGains(gains_computed_);
    QpStatus qp = QpStatus::kSuccess;
    const bool approximated = approximateAndSolveQp(t0, &merit, &qp, &stats);
    const auto t3 = Clock::now();
    if (!approximated) {
      // The failed section has overwritten part of the last QP's LQ data and factors: no
      // gains or multipliers can be recovered from them (finish() zeroes them).
      status = SqpStatus::kNumericalFailure;
      last_qp = QpStatus::kNumericalFailure;
      break;
    }
    stats.cost = merit.cost;
    stats.constraint_violation = merit.violation;
    stats.qp_status = qp;
    last_qp = qp;
    if (!hasSolution(qp)) {
      stats.cost_after = merit.cost;
      stats.constraint_violation_after = merit.violation;
      stats.total_ms = milliseconds(t0, t3);
      result_.statistics.push_back(stats);
      print(iteration, stats);
      status = qp == QpStatus::kNumericalFailure ? SqpStatus::kNumericalFailure
                                                 : SqpStatus::kQpFailed;
      break;
    }

    stats.directional_derivative = directionalDerivative();
    stats.qp_step_rms = stepRms();
    const FilterLineSearchResult ls = filterLineSearch(
        line_search_settings_, merit, stats.directional_derivative, stats.qp_step_rms,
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
    print(iteration, stats);

    if (!ls.accepted) {
      // The iterate is kept. A QP step below the tolerance means it is already stationary.
      status = stats.qp_step_rms < settings_.delta_tol ? SqpStatus::kConverged
                                                       : SqpStatus::kLineSearchFailed;
      break;
    }
    takeAcceptedTrialPoint();
    const Merit previous = merit;
    merit = ls.merit;
    if (stats.step_rms < settings_.delta_tol ||
        (std::abs(merit.cost - previous.cost) < settings_.cost_tol &&
         merit.violation < settings_.g_min)) {
      status = SqpStatus::kConverged;
      break;
    }
  }
  finish(status, merit, last_qp);
  result_.total_ms = millisecondsSince(solve_start);
  return result_;
}

double SqpSolver::milliseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double SqpSolver::millisecondsSince(Clock::time_point a) {
  return milliseconds(a, Clock::now());
}

void SqpSolver::checkArguments(const Eigen::VectorXd& x0,
                               const std::vector<Eigen::VectorXd>& x_guess,
                               const std::vector<Eigen::VectorXd>& u_guess) const {
  checkSize("SqpSolver::solve: x0", static_cast<long>(x0.size()), nx_, "nx of the problem");
  checkSize("SqpSolver::solve: x_guess", static_cast<long>(x_guess.size()), n_ + 1,
            "N+1 state nodes");
  checkSize("SqpSolver::solve: u_guess", static_cast<long>(u_guess.size()), n_,
            "N inputs");
  for (std::size_t k = 0; k < x_guess.size(); ++k) {
    if (x_guess[k].size() != nx_) {
      const std::string what = "SqpSolver::solve: x_guess[" + std::to_string(k) + "]";
      checkSize(what.c_str(), static_cast<long>(x_guess[k].size()), nx_, "nx");
    }
  }
  for (std::size_t k = 0; k < u_guess.size(); ++k) {
    if (u_guess[k].size() != nu_) {
      const std::string what = "SqpSolver::solve: u_guess[" + std::to_string(k) + "]";
      checkSize(what.c_str(), static_cast<long>(u_guess[k].size()), nu_, "nu");
    }
  }
}

// θ and φ of per-node evaluations; x_first is the node-0 state they were evaluated at.
Merit SqpSolver::merit(const std::vector<StageEvaluation>& eval,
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

bool SqpSolver::allOk() const {
  bool ok = true;
  for (const char c : ok_) ok = ok && c != 0;
  return ok;
}

// One SQP iteration's LQ approximation and QP solution in one pipelined parallel section.
//  - Approximation, projection, backward pass: each stage is approximated and projected right
//    away by the same thread (its LQ data, ~25 kB, still in that core's cache), and the
//    backward step at stage k needs only projected stage k (and the value function of k+1).
//    The last of the T threads does the terminal node, then approximates and projects the
//    upper stages [K, N) from the end and runs each backward step right after; the other
//    threads do the lower stages [0, K) from K - 1 down (round robin), publishing each one in
//    ready_, and the last thread continues the backward pass through them as they become
//    ready. With r = backward time / (approximation + projection) time per stage, both sides
//    finish together for K = N (1 + r)(T - 1) / T.
//  - Forward pass and back-substitution: the last thread (whose cache holds the gains) runs
//    the forward pass and publishes its progress in forward_progress_; the other threads
//    recover stages from 0 up right behind it (unit k needs du~_k, dx_k and dx_{k+1}), and
//    the last thread, once through, recovers from N - 1 down. A unit is claimed by exchanging
//    its flag in claimed_; each side stops at the first unit the other side has claimed.
// Which thread computes what changes no result (per-stage work into per-stage slots, fixed
// order of the recursions and of the merit sums), so results are bit-identical for any thread
// count. Returns false if a node's approximation failed or the merit is not finite; otherwise
// the merit of the iterate and, in *qp, the QP's status (the first projection failure in stage
// order, else the backward pass's, the forward pass's, or the first recovery failure). Writes
// the per-phase times into *stats (@p t0: start of the iteration).
bool SqpSolver::approximateAndSolveQp(Clock::time_point t0, Merit* merit_out, QpStatus* qp,
                                      SqpIterationStats* stats) {
  lq_.dx0() = x_hat_ - x_[0];
  // The LQ stages keep the sizes they were allocated with (ShootingProblem's contract), so
  // their dimensions are checked once, before they are filled.
  QpStatus backward = qp_.checkDimensions(lq_);
  QpStatus forward = QpStatus::kSuccess;
  const int threads = pool_.numThreads();
  const int lower = threads == 1 ? 0
                                 : std::min(n_, static_cast<int>(std::lround(
                                                    n_ * (1.0 + kBackwardToStageRatio) *
                                                    (threads - 1) / threads)));
  for (int k = 0; k < n_; ++k) {
    ready_[static_cast<std::size_t>(k)].store(0, std::memory_order_relaxed);
    claimed_[static_cast<std::size_t>(k)].store(0, std::memory_order_relaxed);
  }
  forward_progress_.store(0, std::memory_order_relaxed);
  next_low_unit_.store(0, std::memory_order_relaxed);
  const bool dimensions_ok = backward == QpStatus::kSuccess;
  double backward_seconds = 0.0;
  Clock::time_point backward_end = t0;
  pool_.parallelFor(threads, [&](int /*begin*/, int /*end*/, int thread) {
    const auto t = static_cast<std::size_t>(thread);
    ShootingWorkspace& ws = *workspaces_[t];
    ProjectionScratch& scratch = projection_scratch_[t];
    RiccatiSolver::RecoveryScratch& recovery = recovery_scratch_[t];
    double lq_seconds = 0.0, projection_seconds = 0.0;
    // Approximates node k (the terminal node for k = N) and projects stage k < N; the stage's
    // status is kNumericalFailure if its approximation failed.
    auto stage = [&](int k) {
      const auto i = static_cast<std::size_t>(k);
      const auto s0 = Clock::now();
      evaluation_[i] = StageEvaluation{};
      const bool ok =
          k < n_ ? problem_.approximateStage(k, x_[i], u_[i], x_[i + 1], ws, &lq_.stage(k),
                                             &evaluation_[i])
                 : problem_.approximateTerminal(x_[i], ws, &lq_.terminal(), &evaluation_[i]);
      ok_[i] = ok ? 1 : 0;
      const auto s1 = Clock::now();
      lq_seconds += std::chrono::duration<double>(s1 - s0).count();
      if (k == n_) return ok ? QpStatus::kSuccess : QpStatus::kNumericalFailure;
      QpStatus sk = QpStatus::kNumericalFailure;
      if (ok && dimensions_ok) {
        sk = qp_.projectStage(lq_, k, scratch);
        projection_seconds += std::chrono::duration<double>(Clock::now() - s1).count();
      }
      projection_status_[i] = sk;
      return sk;
    };
    // Back-substitution unit k: costates k + 1 (and 0) and stage k; false if the other side
    // already claimed it.
    auto recoverUnit = [&](int k) {
      if (claimed_[static_cast<std::size_t>(k)].exchange(1, std::memory_order_acq_rel) != 0) {
        return false;
      }
      if (k == 0) qp_.recoverCostate(0, &solution_);
      qp_.recoverCostate(k + 1, &solution_);
      recovery_status_[static_cast<std::size_t>(k)] =
          qp_.recoverStage(lq_, k, &solution_, recovery);
      return true;
    };
    if (thread + 1 < threads) {  // a lower-stage thread, from the top
      for (int k = lower - 1 - thread; k >= 0; k -= threads - 1) {
        stage(k);
        ready_[static_cast<std::size_t>(k)].store(1, std::memory_order_release);
      }
      for (;;) {
        const int k = next_low_unit_.fetch_add(1, std::memory_order_relaxed);
        if (k >= n_) break;
        int progress = 0;
        for (int spins = 0;
             (progress = forward_progress_.load(std::memory_order_acquire)) >= 0 &&
             progress < k + 1;
             ++spins) {
          waitHint(spins);
        }
        if (progress < 0 || !recoverUnit(k)) break;  // no QP solution / the other side's
      }
    } else {
      auto backwardStep = [&](int k) {
        const auto b0 = Clock::now();
        backward = qp_.backwardStage(k, &solution_);
        backward_seconds += std::chrono::duration<double>(Clock::now() - b0).count();
        return backward == QpStatus::kSuccess;
      };
      // The recursion goes on while every stage so far was approximated, projected and
      // factored; the upper stages are still approximated after it stopped.
      bool factoring = stage(n_) == QpStatus::kSuccess && dimensions_ok;
      if (factoring) {
        backward = qp_.beginBackwardPass(lq_, &solution_);
        factoring = backward == QpStatus::kSuccess;
      }
      for (int k = n_ - 1; k >= lower; --k) {
        factoring = stage(k) == QpStatus::kSuccess && factoring;
        if (factoring) factoring = backwardStep(k);
      }
      for (int k = lower - 1; k >= 0 && factoring; --k) {
        const std::atomic<int>& flag = ready_[static_cast<std::size_t>(k)];
        for (int spins = 0; flag.load(std::memory_order_acquire) == 0; ++spins) waitHint(spins);
        factoring = projection_status_[static_cast<std::size_t>(k)] == QpStatus::kSuccess &&
                    backwardStep(k);
      }
      backward_end = Clock::now();
      if (!factoring) {
        forward_progress_.store(-1, std::memory_order_release);  // nothing to recover
      } else {
        qp_.beginForwardPass(lq_, &solution_);
        for (int k = 0; k < n_; ++k) {
          qp_.forwardStage(k, &solution_);
          forward_progress_.store(k + 1, std::memory_order_release);
        }
        forward = qp_.endForwardPass(&solution_);
        for (int k = n_ - 1; k >= 0; --k) {
          if (!recoverUnit(k)) break;  // the lower-stage threads got this far up
        }
      }
    }
    lq_seconds_[t] = lq_seconds;
    projection_seconds_[t] = projection_seconds;
  });
  const auto end = Clock::now();
  stats->factorization_ms = milliseconds(t0, backward_end);
  stats->riccati_ms = milliseconds(backward_end, end);
  stats->lq_approximation_ms = 0.0;
  stats->projection_ms = 0.0;
  for (int t = 0; t < threads; ++t) {
    stats->lq_approximation_ms += 1e3 * lq_seconds_[static_cast<std::size_t>(t)];
    stats->projection_ms += 1e3 * projection_seconds_[static_cast<std::size_t>(t)];
  }
  stats->backward_ms = 1e3 * backward_seconds;
  if (!allOk()) return false;
  *merit_out = merit(evaluation_, x_[0]);
  if (!std::isfinite(merit_out->cost) || !std::isfinite(merit_out->violation)) return false;
  *qp = backward;
  if (backward == QpStatus::kInvalidDimensions) return true;
  if (const int k = firstFailedStage(projection_status_); k >= 0) {
    *qp = qp_.reportProjectionFailure(projection_status_[static_cast<std::size_t>(k)], k);
    return true;
  }
  if (backward != QpStatus::kSuccess) return true;
  *qp = forward;
  if (!hasSolution(forward)) return true;
  if (const int k = firstFailedStage(recovery_status_); k >= 0) {
    *qp = qp_.reportRecoveryFailure(recovery_status_[static_cast<std::size_t>(k)], k);
  }
  return true;
}

// Spin-wait step for a flag another thread of the pool sets within microseconds.
void SqpSolver::waitHint(int spins) {
  if (spins < 4096) {
    ThreadPool::pause();
  } else {
    std::this_thread::yield();  // the other thread may have lost its core
  }
}

// Back-substitution (inputs, gains, multipliers), parallel over stages: the costates first,
// then every stage (it reads the costate of the next one).
QpStatus SqpSolver::recover() {
  pool_.parallelFor(n_ + 1, [this](int begin, int end, int /*thread*/) {
    for (int k = begin; k < end; ++k) qp_.recoverCostate(k, &solution_);
  });
  pool_.parallelFor(n_, [this](int begin, int end, int thread) {
    RiccatiSolver::RecoveryScratch& rs = recovery_scratch_[static_cast<std::size_t>(thread)];
    for (int k = begin; k < end; ++k) {
      recovery_status_[static_cast<std::size_t>(k)] = qp_.recoverStage(lq_, k, &solution_, rs);
    }
  });
  const int k = firstFailedStage(recovery_status_);
  return k < 0 ? QpStatus::kSuccess
               : qp_.reportRecoveryFailure(recovery_status_[static_cast<std::size_t>(k)], k);
}

// The first stage whose status is not kSuccess, or -1.
int SqpSolver::firstFailedStage(const std::vector<QpStatus>& status) {
  for (std::size_t k = 0; k < status.size(); ++k) {
    if (status[k] != QpStatus::kSuccess) return static_cast<int>(k);
  }
  return -1;
}

// Merit of (x_, u_) + alpha (dx, du) into x_trial_, u_trial_.
bool SqpSolver::evaluateTrial(double alpha, Merit* trial) {
  for (int k = 0; k <= n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    x_trial_[i] = x_[i] + alpha * solution_.dx[i];
  }
  for (int k = 0; k < n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    u_trial_[i] = u_[i] + alpha * solution_.du[i];
  }
  pool_.parallelFor(n_ + 1, [this](int begin, int end, int thread) {
    ShootingWorkspace& ws = *workspaces_[static_cast<std::size_t>(thread)];
    for (int k = begin; k < end; ++k) {
      const auto i = static_cast<std::size_t>(k);
      evaluation_trial_[i] = StageEvaluation{};
      const bool ok = k < n_ ? problem_.evaluateStage(k, x_trial_[i], u_trial_[i],
                                                      x_trial_[i + 1], ws, &evaluation_trial_[i])
                             : problem_.evaluateTerminal(x_trial_[i], ws, &evaluation_trial_[i]);
      ok_[i] = ok ? 1 : 0;
    }
  });
  if (!allOk()) return false;
  *trial = merit(evaluation_trial_, x_trial_[0]);
  return std::isfinite(trial->cost) && std::isfinite(trial->violation);
}

// The line search returns as soon as a trial point is accepted, so the accepted point is the
// last one evaluated: adopt it (swapping buffers of equal sizes, no copy).
void SqpSolver::takeAcceptedTrialPoint() {
  std::swap(x_, x_trial_);
  std::swap(u_, u_trial_);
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

RiccatiSettings SqpSolver::riccatiSettings(const SqpSettings& settings) {
  RiccatiSettings r;
  r.compute_feedback_gains = settings.use_feedback_policy;
  return r;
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
    qp_.setComputeFeedbackGains(true);
    if (recover() != QpStatus::kSuccess) {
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
    zeroMultipliers();
  }
}

void SqpSolver::zeroMultipliers() {
  for (auto& K : result_.K) K.setZero();
  for (auto& l : result_.lambda) l.setZero();
  for (auto& v : result_.nu) v.setZero();
  std::fill(result_.nc.begin(), result_.nc.end(), 0);
}

// Non-finite input: there is no finite iterate to return.
void SqpSolver::finishWithoutIterate() {
  result_.status = SqpStatus::kNumericalFailure;
  result_.iterations = 0;
  result_.cost = std::numeric_limits<double>::infinity();
  result_.constraint_violation = std::numeric_limits<double>::infinity();
  for (auto& x : result_.x) x.setZero();
  for (auto& u : result_.u) u.setZero();
  zeroMultipliers();
}

void SqpSolver::print(int iteration, const SqpIterationStats& s) const {
  if (!settings_.verbose) return;
  if (iteration == 0) {
    std::printf(
        "%4s %13s %10s %11s %10s %8s %10s %14s %6s %6s %6s %6s %6s %7s\n", "iter", "cost",
        "theta", "dphi", "step_rms", "alpha", "type", "qp", "lq_ms", "prj_ms", "fac_ms",
        "ric_ms", "ls_ms", "ms");
  }
  std::printf(
      "%4d %13.6e %10.3e %11.3e %10.3e %8.5f %10s %14s %6.3f %6.3f %6.3f %6.3f %6.3f %7.3f\n",
      iteration + 1, s.cost, s.constraint_violation, s.directional_derivative, s.step_rms,
      s.alpha, to_string(s.step_type), to_string(s.qp_status).c_str(), s.lq_approximation_ms,
      s.projection_ms, s.factorization_ms, s.riccati_ms, s.line_search_ms, s.total_ms);
}

}  // namespace legged_nmpc
