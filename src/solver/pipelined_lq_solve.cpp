// Compiled once in the core: PipelinedLqSolver is not a template; its work is per stage
// (microseconds each), nothing gains from inlining it into callers.
#include "legged_nmpc/solver/pipelined_lq_solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace legged_nmpc {
namespace {

using Clock = std::chrono::steady_clock;

double milliseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Time of a backward step / time of the LQ approximation + projection of a stage, used to
// split the stages in PipelinedLqSolver::solve(). The per-stage ratio alone does not give the
// best split (with both threads busy a stage costs more: shared memory bandwidth), so it was
// chosen by timing BM_SqpIterationTrot*/2 over ratios 0.12-0.5 (README.md "Benchmarks").
constexpr double kBackwardToStageRatio = 0.22;

// Spin-wait step for a flag another thread of the pool sets within microseconds.
void waitHint(int spins) {
  if (spins < 4096) {
    ThreadPool::pause();
  } else {
    std::this_thread::yield();  // the other thread may have lost its core
  }
}

// The first stage whose status is not kSuccess, or -1.
int firstFailedStage(const std::vector<QpStatus>& status) {
  for (std::size_t k = 0; k < status.size(); ++k) {
    if (status[k] != QpStatus::kSuccess) return static_cast<int>(k);
  }
  return -1;
}

}  // namespace

PipelinedLqSolver::PipelinedLqSolver(const ShootingProblem& problem, const LqDimensions& dims,
                                     ThreadPool& pool)
    : problem_(problem), pool_(pool), n_(dims.horizon()), riccati_(dims) {
  const RiccatiSolver::Stages stages = riccati_.stages();
  for (int t = 0; t < pool_.numThreads(); ++t) {
    projection_scratch_.push_back(stages.makeProjectionScratch());
    recovery_scratch_.push_back(stages.makeRecoveryScratch());
    workspaces_.push_back(problem_.makeWorkspace());
    if (workspaces_.back() == nullptr) {
      throw std::invalid_argument("PipelinedLqSolver: problem.makeWorkspace() returned null");
    }
  }
  approximated_.assign(static_cast<std::size_t>(n_ + 1), 0);
  projection_status_.assign(static_cast<std::size_t>(n_), QpStatus::kSuccess);
  ready_ = std::vector<std::atomic<int>>(static_cast<std::size_t>(n_));
  claimed_ = std::vector<std::atomic<int>>(static_cast<std::size_t>(n_));
  recovery_status_.assign(static_cast<std::size_t>(n_), QpStatus::kSuccess);
  lq_seconds_.assign(static_cast<std::size_t>(pool_.numThreads()), 0.0);
  projection_seconds_ = lq_seconds_;
}

// The schedule, over the T threads of the pool:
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
// order of the recursions), so results are bit-identical for any thread count.
PipelinedLqSolver::Outcome PipelinedLqSolver::solve(const Eigen::VectorXd& x_hat,
                                                    const std::vector<Eigen::VectorXd>& x,
                                                    const std::vector<Eigen::VectorXd>& u,
                                                    bool compute_gains, LqProblem* lq,
                                                    LqSolution* solution,
                                                    std::vector<StageEvaluation>* evaluation,
                                                    SqpIterationStats* stats) {
  const auto t0 = Clock::now();
  riccati_.setComputeFeedbackGains(compute_gains);
  RiccatiSolver::Stages qp = riccati_.stages();
  std::vector<StageEvaluation>& eval = *evaluation;
  lq->dx0() = x_hat - x[0];
  // The LQ stages keep the sizes they were allocated with (ShootingProblem's contract), so
  // their dimensions are checked once, before they are filled.
  QpStatus backward = qp.checkDimensions(*lq);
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
    RiccatiSolver::Stages::RecoveryScratch& recovery = recovery_scratch_[t];
    double lq_seconds = 0.0, projection_seconds = 0.0;
    // Approximates node k (the terminal node for k = N) and projects stage k < N; the stage's
    // status is kNumericalFailure if its approximation failed.
    auto stage = [&](int k) {
      const auto i = static_cast<std::size_t>(k);
      const auto s0 = Clock::now();
      eval[i] = StageEvaluation{};
      const bool ok =
          k < n_ ? problem_.approximateStage(k, x[i], u[i], x[i + 1], ws, &lq->stage(k), &eval[i])
                 : problem_.approximateTerminal(x[i], ws, &lq->terminal(), &eval[i]);
      approximated_[i] = ok ? 1 : 0;
      const auto s1 = Clock::now();
      lq_seconds += std::chrono::duration<double>(s1 - s0).count();
      if (k == n_) return ok ? QpStatus::kSuccess : QpStatus::kNumericalFailure;
      QpStatus sk = QpStatus::kNumericalFailure;
      if (ok && dimensions_ok) {
        sk = qp.projectStage(*lq, k, scratch);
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
      if (k == 0) qp.recoverCostate(0, solution);
      qp.recoverCostate(k + 1, solution);
      recovery_status_[static_cast<std::size_t>(k)] = qp.recoverStage(*lq, k, solution, recovery);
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
        backward = qp.backwardStage(k, solution);
        backward_seconds += std::chrono::duration<double>(Clock::now() - b0).count();
        return backward == QpStatus::kSuccess;
      };
      // The recursion goes on while every stage so far was approximated, projected and
      // factored; the upper stages are still approximated after it stopped.
      bool factoring = stage(n_) == QpStatus::kSuccess && dimensions_ok;
      if (factoring) {
        backward = qp.beginBackwardPass(*lq, solution);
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
        qp.beginForwardPass(*lq, solution);
        for (int k = 0; k < n_; ++k) {
          qp.forwardStage(k, solution);
          forward_progress_.store(k + 1, std::memory_order_release);
        }
        forward = qp.endForwardPass(solution);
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

  Outcome outcome;
  outcome.approximated =
      std::all_of(approximated_.begin(), approximated_.end(), [](char ok) { return ok != 0; });
  if (!outcome.approximated) return outcome;
  outcome.qp = backward;
  if (backward == QpStatus::kInvalidDimensions) return outcome;
  if (const int k = firstFailedStage(projection_status_); k >= 0) {
    outcome.qp = qp.reportFailure(projection_status_[static_cast<std::size_t>(k)], k);
    return outcome;
  }
  if (backward != QpStatus::kSuccess) return outcome;
  outcome.qp = forward;
  if (!hasSolution(forward)) return outcome;
  if (const int k = firstFailedStage(recovery_status_); k >= 0) {
    outcome.qp = qp.reportFailure(recovery_status_[static_cast<std::size_t>(k)], k);
  }
  return outcome;
}

// Back-substitution (inputs, gains, multipliers), parallel over stages: the costates first,
// then every stage (it reads the costate of the next one).
QpStatus PipelinedLqSolver::computeFeedbackGains(const LqProblem& lq, LqSolution* solution) {
  riccati_.setComputeFeedbackGains(true);
  RiccatiSolver::Stages qp = riccati_.stages();
  pool_.parallelFor(n_ + 1, [&](int begin, int end, int /*thread*/) {
    for (int k = begin; k < end; ++k) qp.recoverCostate(k, solution);
  });
  pool_.parallelFor(n_, [&](int begin, int end, int thread) {
    auto& rs = recovery_scratch_[static_cast<std::size_t>(thread)];
    for (int k = begin; k < end; ++k) {
      recovery_status_[static_cast<std::size_t>(k)] = qp.recoverStage(lq, k, solution, rs);
    }
  });
  const int k = firstFailedStage(recovery_status_);
  return k < 0 ? QpStatus::kSuccess
               : qp.reportFailure(recovery_status_[static_cast<std::size_t>(k)], k);
}

}  // namespace legged_nmpc
