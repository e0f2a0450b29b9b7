#include "legged_nmpc/solver/sqp_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "allocation_counter.h"
#include "legged_nmpc/testing/random_lq_problem.h"
#include "legged_nmpc/testing/sparse_kkt_solver.h"
#include "solver/sqp_test_problems.h"

namespace legged_nmpc {
namespace {

using testing::LinearProblem;
using testing::UnicycleProblem;
using Trajectory = std::vector<Eigen::VectorXd>;

constexpr int kLqHorizon = 12, kLqNx = 4, kLqNu = 3, kLqNcMax = 2;

LqProblem makeTruth(unsigned seed) {
  LqProblem truth(LqDimensions::uniform(kLqHorizon, kLqNx, kLqNu, kLqNcMax));
  std::vector<int> nc(kLqHorizon);
  for (int k = 0; k < kLqHorizon; ++k) nc[static_cast<std::size_t>(k)] = k % 3;  // 0, 1, 2 rows
  std::mt19937 rng(seed);
  fillRandomLqProblem(nc, rng, &truth);
  return truth;
}

Trajectory randomTrajectory(int count, int size, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, scale);
  Trajectory out(static_cast<std::size_t>(count), Eigen::VectorXd(size));
  for (auto& v : out) {
    for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = normal(rng);
  }
  return out;
}

Trajectory constant(int count, const Eigen::VectorXd& v) {
  return Trajectory(static_cast<std::size_t>(count), v);
}

bool allFinite(const SqpResult& r) {
  bool ok = std::isfinite(r.cost) || r.cost == std::numeric_limits<double>::infinity();
  for (const auto& v : r.x) ok = ok && v.allFinite();
  for (const auto& v : r.u) ok = ok && v.allFinite();
  for (const auto& m : r.K) ok = ok && m.allFinite();
  for (const auto& v : r.lambda) ok = ok && v.allFinite();
  for (const auto& v : r.nu) ok = ok && v.allFinite();
  return ok;
}

double maxDifference(const Trajectory& a, const Trajectory& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, (a[k] - b[k]).cwiseAbs().maxCoeff());
  return d;
}

SqpSettings quiet(int threads = 1) {
  SqpSettings s;
  s.num_threads = threads;
  return s;
}

// ---------------------------------------------------------------------------------------------
// LQ problem: the first QP step is the exact solution.

struct LqFixture {
  LqFixture() : truth(makeTruth(11)), problem(truth, 0.05) {
    x0 = randomTrajectory(1, kLqNx, 3)[0];
    // Reference: the same QP, solved once by the sparse KKT (UMFPACK) and by Riccati.
    LqProblem qp = truth;
    qp.dx0() = x0;
    SparseKktSolver kkt(qp.dimensions());
    EXPECT_EQ(kkt.solve(qp, &reference), QpStatus::kSuccess);
    RiccatiSolver riccati(qp.dimensions());
    EXPECT_EQ(riccati.solve(qp, &riccati_solution), QpStatus::kSuccess);
  }
  LqProblem truth;
  LinearProblem problem;
  Eigen::VectorXd x0;
  LqSolution reference{truth.dimensions()};
  LqSolution riccati_solution{truth.dimensions()};
};

// "Converges in one iteration": iteration 1 takes the full QP step (α = 1) and lands on the
// solution; iteration 2 finds a step of RMS ≈ 0 and reports kConverged (iterations == 2, the
// counting of SqpResult::iterations).
TEST(SqpSolverLq, FirstFullStepSolvesTheLqProblem) {
  LqFixture fx;
  SqpSolver sqp(fx.problem, quiet());
  const SqpResult& r = sqp.solve(fx.x0, randomTrajectory(kLqHorizon + 1, kLqNx, 5, 3.0),
                                 randomTrajectory(kLqHorizon, kLqNu, 6, 3.0));
  EXPECT_EQ(r.status, SqpStatus::kConverged);
  ASSERT_EQ(r.iterations, 2);
  ASSERT_EQ(r.statistics.size(), 2u);
  EXPECT_EQ(r.statistics[0].alpha, 1.0);
  EXPECT_GT(r.statistics[0].step_rms, 1.0);  // a real step from the random guess
  EXPECT_LT(r.statistics[1].qp_step_rms, 1e-10);
  EXPECT_LT(r.constraint_violation, 1e-10);

  EXPECT_LT(maxDifference(r.x, fx.reference.dx), 1e-8);
  EXPECT_LT(maxDifference(r.u, fx.reference.du), 1e-8);
  EXPECT_LT(maxDifference(r.lambda, fx.reference.lambda), 1e-8);
  for (int k = 0; k < kLqHorizon; ++k) {
    ASSERT_EQ(r.nc[static_cast<std::size_t>(k)], k % 3);
    EXPECT_LT((r.nu[static_cast<std::size_t>(k)] - fx.reference.nu[static_cast<std::size_t>(k)])
                  .cwiseAbs()
                  .maxCoeff(),
              1e-8)
        << "stage " << k;
    const auto i = static_cast<std::size_t>(k);
    EXPECT_LT((r.K[i] - fx.riccati_solution.K[i]).cwiseAbs().maxCoeff(), 1e-9)
        << "stage " << k;
  }
  EXPECT_EQ(r.time.front(), 0.3);
  EXPECT_NEAR(r.time.back(), 0.3 + 0.05 * kLqHorizon, 1e-12);
}

TEST(SqpSolverLq, OneIterationAlreadyGivesTheSolution) {
  LqFixture fx;
  SqpSettings settings = quiet();
  settings.max_iterations = 1;
  SqpSolver sqp(fx.problem, settings);
  const SqpResult& r = sqp.solve(fx.x0, constant(kLqHorizon + 1, Eigen::VectorXd::Zero(kLqNx)),
                                 constant(kLqHorizon, Eigen::VectorXd::Zero(kLqNu)));
  EXPECT_EQ(r.status, SqpStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_LT(maxDifference(r.x, fx.reference.dx), 1e-8);
  EXPECT_LT(maxDifference(r.u, fx.reference.du), 1e-8);
  EXPECT_EQ(r.statistics[0].alpha, 1.0);
  EXPECT_LT(r.constraint_violation, 1e-10);
  // The gains are computed inside the last allowed iteration here (not afterwards).
  for (int k = 0; k < kLqHorizon; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_LT((r.K[i] - fx.riccati_solution.K[i]).cwiseAbs().maxCoeff(), 1e-9) << "stage " << k;
  }
}

TEST(SqpSolverLq, FeedforwardOnlyPolicyHasZeroGains) {
  LqFixture fx;
  SqpSettings settings = quiet();
  settings.use_feedback_policy = false;
  SqpSolver sqp(fx.problem, settings);
  const SqpResult& r = sqp.solve(fx.x0, constant(kLqHorizon + 1, Eigen::VectorXd::Zero(kLqNx)),
                                 constant(kLqHorizon, Eigen::VectorXd::Zero(kLqNu)));
  EXPECT_EQ(r.status, SqpStatus::kConverged);
  for (const auto& K : r.K) EXPECT_EQ(K.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT(maxDifference(r.u, fx.reference.du), 1e-8);
}

// ---------------------------------------------------------------------------------------------
// Nonlinear problem.

const Eigen::Vector4d kStart(0.0, 0.0, 0.0, 0.0);

// A poor guess: every node at the start, heading backwards at speed, large inputs.
void badGuess(const UnicycleProblem& p, Trajectory* x, Trajectory* u) {
  *x = constant(p.horizon() + 1, Eigen::Vector4d(0.0, 0.0, 3.0, 2.0));
  (*x)[0] = kStart;
  *u = constant(p.horizon(), Eigen::Vector3d(1.0, -2.0, 0.5));
}

// ∂L/∂z of L = φ + λ_0ᵀ(x̂ − x_0) + Σ λ_{k+1}ᵀ(F_k(x_k, u_k) − x_{k+1}) + Σ ν_k h_k by central
// differences of the NLP functions, over every state and input entry; returns max |∂L/∂z|.
double lagrangianGradientNorm(const UnicycleProblem& p, const SqpResult& r) {
  const int n = p.horizon();
  auto lagrangian = [&](const Trajectory& x, const Trajectory& u) {
    double value = p.terminalCost(x[static_cast<std::size_t>(n)]);
    value += r.lambda[0].dot(kStart - x[0]);
    for (int k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const UnicycleProblem::State s = x[i];
      const UnicycleProblem::Input in = u[i];
      value += p.stageCost(s, in);
      value += r.lambda[i + 1].dot(p.flow(s, in) - x[i + 1]);
      value += r.nu[i](0) * UnicycleProblem::equality(s, in);
    }
    return value;
  };
  Trajectory x = r.x, u = r.u;
  const double h = 1e-6;
  double worst = 0.0;
  auto probe = [&](Eigen::VectorXd& v) {
    for (Eigen::Index j = 0; j < v.size(); ++j) {
      const double saved = v(j);
      v(j) = saved + h;
      const double lp = lagrangian(x, u);
      v(j) = saved - h;
      const double lm = lagrangian(x, u);
      v(j) = saved;
      worst = std::max(worst, std::abs(lp - lm) / (2.0 * h));
    }
  };
  for (auto& v : x) probe(v);
  for (auto& v : u) probe(v);
  return worst;
}

TEST(SqpSolverNonlinear, ConvergesToAKktPointFromABadGuess) {
  UnicycleProblem problem;
  SqpSettings settings = quiet();
  settings.max_iterations = 100;
  // Only the step test, tight so that the KKT check below is tight too. (Much tighter and the
  // merit changes of the last steps drown in round-off: the line search then rejects them.)
  settings.delta_tol = 1e-8;
  settings.cost_tol = 0.0;
  SqpSolver sqp(problem, settings);
  Trajectory xg, ug;
  badGuess(problem, &xg, &ug);
  const SqpResult& r = sqp.solve(kStart, xg, ug);
  ASSERT_EQ(r.status, SqpStatus::kConverged) << to_string(r.status);
  EXPECT_GT(r.iterations, 3);  // genuinely nonlinear
  EXPECT_LT(r.constraint_violation, 1e-9);

  // The line search was exercised, and θ went down from the guess to ~0.
  double smallest_alpha = 1.0;
  for (const auto& s : r.statistics) smallest_alpha = std::min(smallest_alpha, s.alpha);
  EXPECT_LT(smallest_alpha, 1.0);
  EXPECT_GT(r.statistics.front().constraint_violation, 1.0);
  EXPECT_LT(r.statistics.back().constraint_violation_after,
            1e-6 * r.statistics.front().constraint_violation);
  for (const auto& s : r.statistics) {
    EXPECT_GT(s.alpha, 0.0);
    EXPECT_GT(s.line_search_trials, 0);
  }

  // Primal feasibility of the NLP itself, and stationarity of its Lagrangian.
  EXPECT_LT((r.x[0] - kStart).norm(), 1e-12);
  for (int k = 0; k < problem.horizon(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_LT((problem.flow(r.x[i], r.u[i]) - r.x[i + 1]).norm(), 1e-9) << "node " << k;
    EXPECT_LT(std::abs(UnicycleProblem::equality(r.x[i], r.u[i])), 1e-9) << "node " << k;
  }
  EXPECT_LT(lagrangianGradientNorm(problem, r), 1e-6);
  // ... which is not trivially true: the multipliers are far from zero.
  EXPECT_GT(r.lambda[0].norm(), 1e-2);
  // The unicycle reached the goal region.
  EXPECT_LT((r.x.back().head<2>() - problem.goal().head<2>()).norm(), 0.1);
}

TEST(SqpSolverNonlinear, CostChangeTestCanEndTheSolve) {
  UnicycleProblem problem;
  SqpSettings settings = quiet();
  settings.max_iterations = 100;
  settings.delta_tol = 1e-14;
  settings.cost_tol = 1e-3;
  SqpSolver sqp(problem, settings);
  Trajectory xg, ug;
  badGuess(problem, &xg, &ug);
  const SqpResult& r = sqp.solve(kStart, xg, ug);
  ASSERT_EQ(r.status, SqpStatus::kConverged);
  const SqpIterationStats& last = r.statistics.back();
  EXPECT_GE(last.step_rms, settings.delta_tol);  // not the step test
  EXPECT_LT(std::abs(last.cost_after - last.cost), settings.cost_tol);
  EXPECT_LT(last.constraint_violation_after, settings.line_search.g_min);
}

TEST(SqpSolverNonlinear, MaxIterationsReturnsTheIterate) {
  UnicycleProblem problem;
  SqpSettings settings = quiet();
  settings.max_iterations = 2;
  SqpSolver sqp(problem, settings);
  Trajectory xg, ug;
  badGuess(problem, &xg, &ug);
  const SqpResult& r = sqp.solve(kStart, xg, ug);
  EXPECT_EQ(r.status, SqpStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_TRUE(allFinite(r));
  EXPECT_EQ(r.cost, r.statistics.back().cost_after);
  EXPECT_EQ(r.constraint_violation, r.statistics.back().constraint_violation_after);
  EXPECT_LT(r.constraint_violation, r.statistics.front().constraint_violation);
}

TEST(SqpSolverNonlinear, WarmStartFromTheSolutionTakesAtMostTwoIterations) {
  UnicycleProblem problem;
  SqpSolver sqp(problem, quiet());
  Trajectory xg, ug;
  badGuess(problem, &xg, &ug);
  SqpSettings many = quiet();
  many.max_iterations = 100;
  SqpSolver cold(problem, many);
  const SqpResult& first = cold.solve(kStart, xg, ug);
  ASSERT_EQ(first.status, SqpStatus::kConverged);
  const Trajectory x_star = first.x, u_star = first.u;
  // Re-solve from the converged solution, also through the aliasing path (guess = result).
  const SqpResult& again = sqp.solve(kStart, x_star, u_star);
  EXPECT_EQ(again.status, SqpStatus::kConverged);
  EXPECT_LE(again.iterations, 2);
  const SqpResult& aliased = cold.solve(kStart, cold.result().x, cold.result().u);
  EXPECT_EQ(aliased.status, SqpStatus::kConverged);
  EXPECT_LE(aliased.iterations, 2);
  EXPECT_LT(maxDifference(aliased.x, x_star), 1e-3);  // one more step of RMS < delta_tol
}

TEST(SqpSolverNonlinear, ResultsAreBitIdenticalForAnyThreadCount) {
  UnicycleProblem problem;
  Trajectory xg, ug;
  badGuess(problem, &xg, &ug);
  SqpSolver one(problem, quiet(1));
  const SqpResult& a = one.solve(kStart, xg, ug);
  for (int threads : {2, 3, 4}) {
    SqpSolver many(problem, quiet(threads));
    EXPECT_EQ(many.numThreads(), threads);
    const SqpResult& b = many.solve(kStart, xg, ug);
    ASSERT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.constraint_violation, b.constraint_violation);
    EXPECT_EQ(maxDifference(a.x, b.x), 0.0);
    EXPECT_EQ(maxDifference(a.u, b.u), 0.0);
    EXPECT_EQ(maxDifference(a.lambda, b.lambda), 0.0);
    EXPECT_EQ(maxDifference(a.nu, b.nu), 0.0);
    for (std::size_t k = 0; k < a.K.size(); ++k) EXPECT_EQ((a.K[k] - b.K[k]).norm(), 0.0);
    for (std::size_t i = 0; i < a.statistics.size(); ++i) {
      EXPECT_EQ(a.statistics[i].cost, b.statistics[i].cost);
      EXPECT_EQ(a.statistics[i].alpha, b.statistics[i].alpha);
      EXPECT_EQ(a.statistics[i].directional_derivative, b.statistics[i].directional_derivative);
    }
  }
}

// solve(..., max_iterations) is the solve of a solver with settings.max_iterations that small,
// bit for bit: the gains come from the last allowed iteration of this call.
TEST(SqpSolverNonlinear, PerCallIterationLimitMatchesTheSetting) {
  UnicycleProblem problem;
  Trajectory xg, ug;
  badGuess(problem, &xg, &ug);
  SqpSettings many = quiet(2);
  many.max_iterations = 20;
  SqpSolver sqp(problem, many);
  for (int limit : {1, 3}) {
    SqpSettings settings = many;
    settings.max_iterations = limit;
    SqpSolver fixed(problem, settings);
    const SqpResult& a = fixed.solve(kStart, xg, ug);
    sqp.solve(kStart, xg, ug);  // a longer solve in between changes nothing
    const SqpResult& b = sqp.solve(kStart, xg, ug, limit);
    EXPECT_EQ(b.status, SqpStatus::kMaxIterations);
    ASSERT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(maxDifference(a.x, b.x), 0.0);
    EXPECT_EQ(maxDifference(a.u, b.u), 0.0);
    EXPECT_EQ(maxDifference(a.lambda, b.lambda), 0.0);
    for (std::size_t k = 0; k < a.K.size(); ++k) EXPECT_EQ((a.K[k] - b.K[k]).norm(), 0.0);
  }
  EXPECT_THROW(sqp.solve(kStart, xg, ug, 0), std::invalid_argument);
  try {
    sqp.solve(kStart, xg, ug, 21);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_iterations is 21, expected 1..20"),
              std::string::npos);
  }
}

TEST(SqpSolverNonlinear, SolveDoesNotAllocateAfterTheFirstCall) {
  UnicycleProblem problem;
  Trajectory xg, ug;
  badGuess(problem, &xg, &ug);
  for (int threads : {1, 2}) {
    SqpSettings settings = quiet(threads);
    settings.max_iterations = 20;
    SqpSolver sqp(problem, settings);
    const Eigen::VectorXd x0 = kStart;  // (a Vector4d argument would convert, allocating)
    sqp.solve(x0, xg, ug);  // warm-up
    long allocations = 0;
    int iterations = 0;
    {
      testing::AllocationCounter counter;
      const SqpResult& r = sqp.solve(x0, xg, ug);
      iterations = r.iterations;
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << "threads=" << threads;
    EXPECT_GT(iterations, 3);  // line searches and several QPs were covered
  }
}

TEST(SqpSolverNonlinear, VerbosePrintsOneRowPerIteration) {
  UnicycleProblem problem;
  SqpSettings settings = quiet();
  settings.verbose = true;
  settings.max_iterations = 3;
  SqpSolver sqp(problem, settings);
  Trajectory xg, ug;
  badGuess(problem, &xg, &ug);
  ::testing::internal::CaptureStdout();
  const SqpResult& r = sqp.solve(kStart, xg, ug);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), r.iterations + 1);  // header + rows
  EXPECT_NE(out.find("theta"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Bad inputs and failures.

TEST(SqpSolverInputs, WrongSizesThrowWithExpectedAndActual) {
  LqFixture fx;
  SqpSolver sqp(fx.problem, quiet());
  const Trajectory xg = constant(kLqHorizon + 1, Eigen::VectorXd::Zero(kLqNx));
  const Trajectory ug = constant(kLqHorizon, Eigen::VectorXd::Zero(kLqNu));
  auto message = [&](const Eigen::VectorXd& x0, const Trajectory& x, const Trajectory& u) {
    try {
      sqp.solve(x0, x, u);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_EQ(message(Eigen::VectorXd::Zero(5), xg, ug),
            "SqpSolver::solve: x0 has size 5, expected 4; hint: nx of the problem");
  EXPECT_NE(message(fx.x0, Trajectory(xg.begin(), xg.end() - 1), ug)
                .find("x_guess has size 12, expected 13"),
            std::string::npos);
  EXPECT_NE(message(fx.x0, xg, Trajectory(ug.begin(), ug.end() - 1))
                .find("u_guess has size 11, expected 12"),
            std::string::npos);
  Trajectory bad_x = xg;
  bad_x[7] = Eigen::VectorXd::Zero(3);
  EXPECT_NE(message(fx.x0, bad_x, ug).find("x_guess[7] has size 3, expected 4"),
            std::string::npos);
  Trajectory bad_u = ug;
  bad_u[2] = Eigen::VectorXd::Zero(4);
  EXPECT_NE(message(fx.x0, xg, bad_u).find("u_guess[2] has size 4, expected 3"),
            std::string::npos);
}

TEST(SqpSolverInputs, InvalidSettingsThrow) {
  LqFixture fx;
  SqpSettings s = quiet();
  s.line_search.alpha_decay = 1.0;
  EXPECT_THROW(SqpSolver(fx.problem, s), std::invalid_argument);
  s = quiet();
  s.num_threads = 0;
  EXPECT_THROW(SqpSolver(fx.problem, s), std::invalid_argument);
}

TEST(SqpSolverInputs, NanInTheGuessIsANumericalFailureWithoutNan) {
  LqFixture fx;
  SqpSolver sqp(fx.problem, quiet());
  Trajectory xg = constant(kLqHorizon + 1, Eigen::VectorXd::Ones(kLqNx));
  Trajectory ug = constant(kLqHorizon, Eigen::VectorXd::Ones(kLqNu));
  sqp.solve(fx.x0, xg, ug);  // a good solve first: its numbers must not leak into the failure
  xg[4](1) = std::numeric_limits<double>::quiet_NaN();
  const SqpResult& r = sqp.solve(fx.x0, xg, ug);
  EXPECT_EQ(r.status, SqpStatus::kNumericalFailure);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_TRUE(allFinite(r));
  EXPECT_EQ(r.x[4].norm(), 0.0);  // no finite iterate existed: zeros
  Eigen::VectorXd bad_x0 = fx.x0;
  bad_x0(0) = std::numeric_limits<double>::infinity();
  xg[4](1) = 1.0;
  EXPECT_EQ(sqp.solve(bad_x0, xg, ug).status, SqpStatus::kNumericalFailure);
}

// Fails approximateStage at one stage from the n-th approximation of that stage on.
class FailingProblem : public LinearProblem {
 public:
  FailingProblem(const LqProblem& truth, int stage, int fail_from_call)
      : LinearProblem(truth, 0.05), stage_(stage), fail_from_call_(fail_from_call) {}
  bool approximateStage(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                        const Eigen::VectorXd& x_next, ShootingWorkspace& ws, LqStage* stage,
                        StageEvaluation* value) const override {
    const bool ok = LinearProblem::approximateStage(k, x, u, x_next, ws, stage, value);
    if (k == stage_ && ++calls_ >= fail_from_call_) {
      stage->A(0, 0) = std::numeric_limits<double>::quiet_NaN();  // what it would return
      return false;
    }
    return ok;
  }

 private:
  int stage_, fail_from_call_;
  mutable std::atomic<int> calls_{0};
};

// With 1-3 threads, for a stage a lower-stage thread approximates (3) and one the backward
// thread does itself (the last stage), while the other stages are approximated, projected and
// factored around it (PipelinedLqSolver::solve).
TEST(SqpSolverInputs, FailingApproximationIsANumericalFailureWithTheLastIterate) {
  const LqProblem truth = makeTruth(11);
  const Trajectory xg = randomTrajectory(kLqHorizon + 1, kLqNx, 5);
  const Trajectory ug = randomTrajectory(kLqHorizon, kLqNu, 6);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Ones(kLqNx);
  for (const int stage : {3, kLqHorizon - 1}) {
    for (const int threads : {1, 2, 3}) {
      SCOPED_TRACE("stage " + std::to_string(stage) + ", threads " + std::to_string(threads));
      {
        FailingProblem problem(truth, stage, 1);  // fails at once: the guess is returned
        SqpSolver sqp(problem, quiet(threads));
        const SqpResult& r = sqp.solve(x0, xg, ug);
        EXPECT_EQ(r.status, SqpStatus::kNumericalFailure);
        EXPECT_EQ(r.iterations, 0);
        EXPECT_TRUE(allFinite(r));
        EXPECT_EQ(maxDifference(r.x, xg), 0.0);
        EXPECT_EQ(maxDifference(r.u, ug), 0.0);
      }
      {
        FailingProblem problem(truth, stage, 2);  // fails at the second iteration
        SqpSolver sqp(problem, quiet(threads));
        const SqpResult& r = sqp.solve(x0, xg, ug);
        EXPECT_EQ(r.status, SqpStatus::kNumericalFailure);
        EXPECT_EQ(r.iterations, 1);
        EXPECT_TRUE(allFinite(r));
        EXPECT_GT(maxDifference(r.x, xg), 0.1);  // the first step was taken
        EXPECT_EQ(r.cost, r.statistics[0].cost_after);
        // The failed approximation overwrote part of the first QP's data: no gains or
        // multipliers from it (they would mix two linearizations).
        for (const auto& K : r.K) EXPECT_EQ(K.cwiseAbs().maxCoeff(), 0.0);
        for (const auto& l : r.lambda) EXPECT_EQ(l.cwiseAbs().maxCoeff(), 0.0);
        for (const auto& v : r.nu) EXPECT_EQ(v.size() ? v.cwiseAbs().maxCoeff() : 0.0, 0.0);
      }
    }
  }
}

// Trial points can never be evaluated: every step length is rejected, the iterate is kept.
class UnevaluableProblem : public LinearProblem {
 public:
  using LinearProblem::LinearProblem;
  bool evaluateStage(int, const Eigen::VectorXd&, const Eigen::VectorXd&,
                     const Eigen::VectorXd&, ShootingWorkspace&,
                     StageEvaluation*) const override {
    return false;
  }
};

TEST(SqpSolverInputs, RejectedStepsAreALineSearchFailure) {
  const LqProblem truth = makeTruth(11);
  UnevaluableProblem problem(truth, 0.05);
  SqpSolver sqp(problem, quiet());
  const Trajectory xg = randomTrajectory(kLqHorizon + 1, kLqNx, 5);
  const Trajectory ug = randomTrajectory(kLqHorizon, kLqNu, 6);
  const SqpResult& r = sqp.solve(Eigen::VectorXd::Ones(kLqNx), xg, ug);
  EXPECT_EQ(r.status, SqpStatus::kLineSearchFailed);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.statistics[0].alpha, 0.0);
  EXPECT_EQ(r.statistics[0].line_search_trials, 14);  // α = 1 .. 2^-13
  EXPECT_EQ(maxDifference(r.x, xg), 0.0);
  EXPECT_EQ(r.cost, r.statistics[0].cost);
  // The QP succeeded, so its policy is returned with the unchanged iterate.
  EXPECT_GT(r.K[0].norm(), 0.0);
}

// Also with the projection pipelined over 2 and 3 threads (PipelinedLqSolver), for a failing
// stage the lower-stage threads handle (2) and one the backward thread projects itself (the
// last stage with two rows).
TEST(SqpSolverInputs, RankDeficientEqualitiesAreAQpFailure) {
  for (const bool late : {false, true}) {
    for (int threads : {1, 2, 3}) {
      LqProblem truth = makeTruth(11);
      int stage = 2;
      if (late) {
        for (int k = truth.horizon() - 1; k > 2; --k) {
          if (truth.stage(k).numConstraints() >= 2) {
            stage = k;
            break;
          }
        }
        ASSERT_GT(stage, 2);
      }
      LqStage& s = truth.stage(stage);
      ASSERT_GE(s.numConstraints(), 2);
      s.D().row(1) = 2.0 * s.D().row(0);
      s.C().row(1) = 2.0 * s.C().row(0);
      LinearProblem problem(truth, 0.05);
      SqpSolver sqp(problem, quiet(threads));
      const Trajectory xg = randomTrajectory(kLqHorizon + 1, kLqNx, 5);
      const Trajectory ug = randomTrajectory(kLqHorizon, kLqNu, 6);
      const SqpResult& r = sqp.solve(Eigen::VectorXd::Ones(kLqNx), xg, ug);
      SCOPED_TRACE("stage " + std::to_string(stage) + ", threads " + std::to_string(threads));
      EXPECT_EQ(r.status, SqpStatus::kQpFailed);
      ASSERT_EQ(r.iterations, 1);
      EXPECT_EQ(r.statistics[0].qp_status, QpStatus::kRankDeficientConstraints);
      EXPECT_EQ(maxDifference(r.x, xg), 0.0);
      EXPECT_TRUE(allFinite(r));
      for (const auto& K : r.K) EXPECT_EQ(K.norm(), 0.0);
    }
  }
}

TEST(SqpStatus, NamesForLogs) {
  EXPECT_STREQ(to_string(SqpStatus::kConverged), "converged");
  EXPECT_STREQ(to_string(SqpStatus::kMaxIterations), "max_iterations");
  EXPECT_STREQ(to_string(SqpStatus::kLineSearchFailed), "line_search_failed");
  EXPECT_STREQ(to_string(SqpStatus::kQpFailed), "qp_failed");
  EXPECT_STREQ(to_string(SqpStatus::kNumericalFailure), "numerical_failure");
  EXPECT_TRUE(isUsable(SqpStatus::kMaxIterations));
  EXPECT_FALSE(isUsable(SqpStatus::kLineSearchFailed));
}

}  // namespace
}  // namespace legged_nmpc
