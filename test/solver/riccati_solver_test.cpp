#include "legged_nmpc/solver/riccati_solver.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <limits>
#include <random>
#include <thread>

#include "allocation_counter.h"
#include "legged_nmpc/testing/random_lq_problem.h"
#include "legged_nmpc/testing/sparse_kkt_solver.h"
#include "solver/lq_test_utils.h"

namespace legged_nmpc {
namespace {

using testing::kktResiduals;
using testing::maxRelativeError;

// Equality rows per stage varying 0..16 (as over a gait cycle), seeded.
std::vector<int> varyingConstraints(int horizon, int nc_max, std::mt19937& rng) {
  std::uniform_int_distribution<int> dist(0, nc_max);
  std::vector<int> nc(static_cast<std::size_t>(horizon));
  for (int& n : nc) n = dist(rng);
  return nc;
}

// Compares every output of the Riccati solver with the UMFPACK reference (gains from tail
// problems) to 1e-8 relative, and checks the KKT residuals directly.
// @p gain_stages: stages whose gains/value function are checked (empty: all; the reference
// needs one factorization per stage, so long horizons check a spread of stages).
void expectMatchesReference(const LqProblem& problem, std::vector<int> gain_stages = {}) {
  const LqDimensions& dims = problem.dimensions();
  RiccatiSolver solver(dims);
  SparseKktSolver reference(dims);
  LqSolution ours(dims), ref(dims);
  ASSERT_EQ(solver.solve(problem, &ours), QpStatus::kSuccess);
  ASSERT_EQ(reference.solveWithGains(problem, &ref, gain_stages), QpStatus::kSuccess);
  EXPECT_LT(maxRelativeError(ours.dx, ref.dx), 1e-8);
  EXPECT_LT(maxRelativeError(ours.du, ref.du), 1e-8);
  EXPECT_LT(maxRelativeError(ours.lambda, ref.lambda), 1e-8);
  EXPECT_LT(maxRelativeError(ours.nu, ref.nu), 1e-8);
  if (gain_stages.empty()) {
    for (int k = 0; k < dims.horizon(); ++k) gain_stages.push_back(k);
  }
  for (int k : gain_stages) {
    EXPECT_LT(testing::relativeError(ours.K[k], ref.K[k]), 1e-8) << "stage " << k;
    EXPECT_LT(testing::relativeError(ours.k_ff[k], ref.k_ff[k]), 1e-8) << "stage " << k;
    EXPECT_LT(testing::relativeError(ours.P[k], ref.P[k]), 1e-8) << "node " << k;
    EXPECT_LT(testing::relativeError(ours.p[k], ref.p[k]), 1e-8) << "node " << k;
    EXPECT_NEAR(ours.value_constant[k], ref.value_constant[k],
                1e-8 * std::max(1.0, std::abs(ref.value_constant[k])))
        << "node " << k;
  }
  EXPECT_LT(testing::relativeError(ours.P.back(), ref.P.back()), 1e-14);
  EXPECT_LT(testing::relativeError(ours.p.back(), ref.p.back()), 1e-14);
  EXPECT_EQ(ours.nc, ref.nc);
  const testing::KktResiduals r = kktResiduals(problem, ours);
  EXPECT_LE(r.stationarity_x, 1e-9);
  EXPECT_LE(r.stationarity_u, 1e-9);
  EXPECT_LE(r.dynamics, 1e-9);
  EXPECT_LE(r.equalities, 1e-9);
}

TEST(RiccatiSolver, MatchesSparseReferenceOnTrotShapedProblems) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 2; ++trial) {
    LqProblem problem(LqDimensions::uniform(67, 24, 24, 16));
    fillRandomLqProblem(varyingConstraints(67, 16, rng), rng, &problem);
    SCOPED_TRACE(trial);
    expectMatchesReference(problem, {0, 1, 2, 33, 64, 65, 66});
  }
}

TEST(RiccatiSolver, MatchesSparseReferenceOnTrotProblemWith14Rows) {
  expectMatchesReference(makeTrotShapedLqProblem(3), {0, 20, 45, 66});
}

// The locomotion costs have no state-input terms: a zero S skips its gather and rotation in the
// projection and its product in the recovery (ProjectedStage::s_zero). Every other stage keeps
// its S, so both paths meet in one recursion.
TEST(RiccatiSolver, MatchesSparseReferenceWithZeroCrossTerms) {
  LqProblem problem = makeTrotShapedLqProblem(4);
  for (int k = 0; k < problem.horizon(); k += 2) problem.stage(k).S.setZero();
  expectMatchesReference(problem, {0, 1, 20, 45, 66});
}

// The legged equality pattern (unit "force = 0" rows, velocity rows on the joint velocities)
// with a random contact combination per stage, as over a gait tour; on some stages the force
// rows get a non-zero C and a non-unit pivot and the velocity rows touch forces too, so every
// branch of the structure detection is exercised against the reference.
TEST(RiccatiSolver, MatchesSparseReferenceOnLeggedPatterns) {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 2; ++trial) {
    LqProblem problem(LqDimensions::uniform(40, 24, 24, 16));
    fillRandomLqProblem(std::vector<int>(40, 0), rng, &problem);
    for (int k = 0; k < 40; ++k) {
      std::uniform_int_distribution<int> pattern(0, 15);
      const int p = pattern(rng);
      LqStage& st = problem.stage(k);
      fillLeggedConstraintPattern({(p & 1) != 0, (p & 2) != 0, (p & 4) != 0, (p & 8) != 0}, rng,
                                  &st);
      if (k % 3 == 1) {
        for (int i = 0; i < st.numConstraints(); ++i) {
          if (st.D().row(i).tail(12).isZero()) {
            st.D().row(i) *= -2.5;
            st.C().row(i) = randomGaussianMatrix(1, 24, rng);
          } else {
            st.D()(i, 2) = 0.75;
          }
        }
      }
    }
    SCOPED_TRACE(trial);
    expectMatchesReference(problem, {0, 1, 13, 38, 39});
  }
}

TEST(RiccatiSolver, MatchesSparseReferenceOnDenseTrotShapedProblem) {
  expectMatchesReference(makeDenseTrotShapedLqProblem(5), {0, 30, 66});
}

TEST(RiccatiSolver, MatchesSparseReferenceOnSmallProblemsWithVaryingSizes) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    std::uniform_int_distribution<int> horizon(1, 6), nx(1, 5), nu(0, 4);
    LqDimensions dims;
    const int n = horizon(rng);
    for (int k = 0; k <= n; ++k) dims.nx.push_back(nx(rng));
    for (int k = 0; k < n; ++k) {
      dims.nu.push_back(nu(rng));
      dims.nc_max.push_back(dims.nu.back());
    }
    std::vector<int> nc;
    for (int k = 0; k < n; ++k) {
      nc.push_back(std::uniform_int_distribution<int>(0, dims.nu[k])(rng));
    }
    LqProblem problem(dims);
    fillRandomLqProblem(nc, rng, &problem);
    SCOPED_TRACE(trial);
    expectMatchesReference(problem);
  }
}

TEST(RiccatiSolver, SingleStage) {
  std::mt19937 rng(5);
  LqProblem problem(LqDimensions::uniform(1, 6, 4, 2));
  fillRandomLqProblem({2}, rng, &problem);
  expectMatchesReference(problem);
}

TEST(RiccatiSolver, NoEqualitiesAnywhere) {
  std::mt19937 rng(6);
  LqProblem problem(LqDimensions::uniform(10, 8, 5, 0));
  fillRandomLqProblem(std::vector<int>(10, 0), rng, &problem);
  expectMatchesReference(problem);
}

TEST(RiccatiSolver, AllInputsConstrained) {
  std::mt19937 rng(8);
  LqProblem problem(LqDimensions::uniform(8, 6, 4, 4));
  fillRandomLqProblem(std::vector<int>(8, 4), rng, &problem);
  // du = -D^-1 (C dx + e) is then fixed: keep the closed loop A - B D^-1 C tame so that the
  // absolute KKT residual bound is meaningful.
  for (int k = 0; k < 8; ++k) {
    problem.stage(k).D() = Eigen::MatrixXd::Identity(4, 4) + 0.2 * problem.stage(k).D();
    problem.stage(k).C() *= 0.1;
  }
  expectMatchesReference(problem);
  // du is then fully determined by the equalities: du = -D^-1 (C dx + e).
  RiccatiSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions());
  ASSERT_EQ(solver.solve(problem, &s), QpStatus::kSuccess);
  for (int k = 0; k < 8; ++k) {
    const LqStage& st = problem.stage(k);
    const Eigen::VectorXd expected = -st.D().lu().solve(st.C() * s.dx[k] + st.e());
    EXPECT_LT((s.du[k] - expected).norm(), 1e-10);
  }
}

// Choose the primal-dual solution first, then the offsets and gradients that make it the KKT
// point; the solver must return exactly that point.
TEST(RiccatiSolver, RecoversManufacturedSolution) {
  std::mt19937 rng(21);
  const int n = 12, nx = 7, nu = 5;
  LqProblem problem(LqDimensions::uniform(n, nx, nu, 4));
  const std::vector<int> nc = {0, 1, 2, 3, 4, 4, 3, 0, 2, 1, 4, 0};
  fillRandomLqProblem(nc, rng, &problem);
  std::vector<Eigen::VectorXd> x, u, lam, nu_star;
  for (int k = 0; k <= n; ++k) {
    x.push_back(randomGaussianMatrix(nx, 1, rng));
    lam.push_back(randomGaussianMatrix(nx, 1, rng));
  }
  for (int k = 0; k < n; ++k) {
    u.push_back(randomGaussianMatrix(nu, 1, rng));
    nu_star.push_back(randomGaussianMatrix(nc[k], 1, rng));
  }
  problem.dx0() = x[0];
  for (int k = 0; k < n; ++k) {
    LqStage& s = problem.stage(k);
    s.b = x[k + 1] - s.A * x[k] - s.B * u[k];
    s.e() = -(s.C() * x[k] + s.D() * u[k]);
    s.r = -(s.R * u[k] + s.S * x[k] + s.B.transpose() * lam[k + 1] +
            s.D().transpose() * nu_star[k]);
    s.q = -(s.Q * x[k] + s.S.transpose() * u[k] + s.A.transpose() * lam[k + 1] - lam[k] +
            s.C().transpose() * nu_star[k]);
  }
  problem.terminal().q = lam[n] - problem.terminal().Q * x[n];

  RiccatiSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions());
  ASSERT_EQ(solver.solve(problem, &s), QpStatus::kSuccess);
  for (int k = 0; k <= n; ++k) {
    EXPECT_LT((s.dx[k] - x[k]).norm(), 1e-9) << k;
    EXPECT_LT((s.lambda[k] - lam[k]).norm(), 1e-9) << k;
  }
  for (int k = 0; k < n; ++k) {
    EXPECT_LT((s.du[k] - u[k]).norm(), 1e-9) << k;
    EXPECT_LT((s.equalityMultipliers(k) - nu_star[k]).norm(), 1e-9) << k;
  }
}

// n = 2, m = 1, N = 3 double integrator, A = [1 1; 0 1], B = [0; 1], Q = I, R = 1, Q_N = I.
// Hand computation (exact fractions), H_k = R + B^T P_{k+1} B, G_k = B^T P_{k+1} A,
// K_k = -G_k / H_k, P_k = Q + A^T P_{k+1} A - G_k^T G_k / H_k:
//   P_3 = I
//   k=2: B^T P_3 = [0 1], H = 2,   G = [0 1],     K_2 = [0, -1/2],    P_2 = [2 1; 1 5/2]
//   k=1: B^T P_2 = [1 5/2], H = 7/2, G = [1 7/2], K_1 = [-2/7, -1],  P_1 = [19/7 2; 2 4]
//   k=0: B^T P_1 = [2 4], H = 5,   G = [2 6],     K_0 = [-2/5, -6/5], P_0 = [102 81; 81 158]/35
//   V_0([1; 0]) = 1/2 * 102/35 = 51/35.
TEST(RiccatiSolver, TinyLqrMatchesHandComputation) {
  LqProblem problem(LqDimensions::uniform(3, 2, 1, 0));
  for (int k = 0; k < 3; ++k) {
    LqStage& s = problem.stage(k);
    s.A << 1, 1, 0, 1;
    s.B << 0, 1;
    s.Q.setIdentity();
    s.R << 1;
  }
  problem.terminal().Q.setIdentity();
  problem.dx0() << 1, 0;
  RiccatiSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions());
  ASSERT_EQ(solver.solve(problem, &s), QpStatus::kSuccess);
  Eigen::Matrix2d P2, P1, P0;
  P2 << 2, 1, 1, 2.5;
  P1 << 19.0 / 7, 2, 2, 4;
  P0 << 102.0 / 35, 81.0 / 35, 81.0 / 35, 158.0 / 35;
  EXPECT_LT((s.P[3] - Eigen::Matrix2d::Identity()).norm(), 1e-14);
  EXPECT_LT((s.P[2] - P2).norm(), 1e-14);
  EXPECT_LT((s.P[1] - P1).norm(), 1e-14);
  EXPECT_LT((s.P[0] - P0).norm(), 1e-14);
  EXPECT_LT((s.K[2] - Eigen::RowVector2d(0, -0.5)).norm(), 1e-14);
  EXPECT_LT((s.K[1] - Eigen::RowVector2d(-2.0 / 7, -1)).norm(), 1e-14);
  EXPECT_LT((s.K[0] - Eigen::RowVector2d(-0.4, -1.2)).norm(), 1e-14);
  EXPECT_NEAR(s.objective(), 51.0 / 35, 1e-14);
  // Forward pass: du_0 = K_0 dx_0 = -2/5, dx_1 = A dx_0 + B du_0 = [1, -2/5].
  EXPECT_NEAR(s.du[0](0), -0.4, 1e-14);
  EXPECT_LT((s.dx[1] - Eigen::Vector2d(1, -0.4)).norm(), 1e-14);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.k_ff[k](0), 0.0, 1e-15);
}

TEST(RiccatiSolver, ObjectiveEqualsCostOfReturnedTrajectory) {
  LqProblem problem = makeTrotShapedLqProblem(9);
  RiccatiSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions());
  ASSERT_EQ(solver.solve(problem, &s), QpStatus::kSuccess);
  double cost = 0.0;
  for (int k = 0; k < problem.horizon(); ++k) {
    const LqStage& st = problem.stage(k);
    cost += 0.5 * s.dx[k].dot(st.Q * s.dx[k]) + s.du[k].dot(st.S * s.dx[k]) +
            0.5 * s.du[k].dot(st.R * s.du[k]) + st.q.dot(s.dx[k]) + st.r.dot(s.du[k]);
  }
  const Eigen::VectorXd& xn = s.dx.back();
  cost += 0.5 * xn.dot(problem.terminal().Q * xn) + problem.terminal().q.dot(xn);
  EXPECT_NEAR(s.objective(), cost, 1e-9 * std::abs(cost));
}

TEST(RiccatiSolver, RankDeficientConstraintsAreReportedWithTheStage) {
  std::mt19937 rng(31);
  LqProblem problem(LqDimensions::uniform(5, 4, 3, 3));
  fillRandomLqProblem({1, 2, 2, 1, 0}, rng, &problem);
  problem.stage(2).D().row(1) = 2.0 * problem.stage(2).D().row(0);  // duplicate direction
  RiccatiSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions());
  EXPECT_EQ(solver.solve(problem, &s), QpStatus::kRankDeficientConstraints);
  EXPECT_EQ(solver.info().failed_stage, 2);
  EXPECT_TRUE(testing::allFinite(s));
  EXPECT_EQ(s.dx[1].norm(), 0.0);
}

TEST(RiccatiSolver, MoreConstraintRowsThanInputsAreReported) {
  std::mt19937 rng(32);
  LqProblem problem(LqDimensions::uniform(4, 4, 2, 3));
  fillRandomLqProblem({1, 0, 3, 2}, rng, &problem);
  RiccatiSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions());
  EXPECT_EQ(solver.solve(problem, &s), QpStatus::kRankDeficientConstraints);
  EXPECT_EQ(solver.info().failed_stage, 2);
  EXPECT_TRUE(testing::allFinite(s));
}

TEST(RiccatiSolver, NonFiniteDataGivesNumericalFailureAndFiniteOutputs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int where = 0; where < 6; ++where) {
    LqProblem problem = makeTrotShapedLqProblem(4);
    switch (where) {
      case 0: problem.stage(10).A(3, 4) = nan; break;
      case 1: problem.stage(66).R(0, 0) = nan; break;
      case 2: problem.stage(0).D()(2, 2) = inf; break;
      case 3: problem.stage(30).q(1) = nan; break;
      case 4: problem.terminal().Q(5, 5) = nan; break;
      case 5: problem.dx0()(0) = nan; break;
    }
    RiccatiSolver solver(problem.dimensions());
    LqSolution s(problem.dimensions());
    EXPECT_EQ(solver.solve(problem, &s), QpStatus::kNumericalFailure) << where;
    EXPECT_TRUE(testing::allFinite(s)) << where;
  }
}

TEST(RiccatiSolver, NonPositiveDefiniteInputHessianIsRegularizedAndReported) {
  std::mt19937 rng(41);
  LqProblem problem(LqDimensions::uniform(6, 3, 2, 1));
  fillRandomLqProblem({0, 1, 0, 0, 0, 0}, rng, &problem);
  // Zero cost and zero dynamics sensitivity on the inputs of the last stage: H_5 = 0 (PSD,
  // singular), so the plain Cholesky fails and the solver must shift.
  LqStage& last = problem.stage(5);
  last.R.setZero();
  last.S.setZero();
  last.r.setZero();
  last.B.setZero();
  RiccatiSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions());
  EXPECT_EQ(solver.solve(problem, &s), QpStatus::kRegularized);
  EXPECT_EQ(solver.info().num_regularized_stages, 1);
  EXPECT_GT(solver.info().max_regularization, 0.0);
  EXPECT_TRUE(testing::allFinite(s));
  // The regularized step of the inputs with no effect is zero; the rest is still a KKT point.
  EXPECT_LT(s.du[5].norm(), 1e-12);
  EXPECT_LE(kktResiduals(problem, s).max(), 1e-9);
}

TEST(RiccatiSolver, StronglyIndefiniteHessianBeyondTheCapIsNotPositiveDefinite) {
  std::mt19937 rng(42);
  LqProblem problem(LqDimensions::uniform(3, 3, 2, 0));
  fillRandomLqProblem({0, 0, 0}, rng, &problem);
  problem.stage(1).R = -1e12 * Eigen::MatrixXd::Identity(2, 2);
  problem.stage(1).S.setZero();
  RiccatiSettings settings;
  // rho is relative to max(1, |diag W_uu|) ~ 1e12: a cap of 0.1 allows rho <= ~1e11, too small
  // to make W_uu ~ -1e12 I positive definite, so the solver must give up.
  settings.regularization_max = 1e-1;
  RiccatiSolver solver(problem.dimensions(), settings);
  LqSolution s(problem.dimensions());
  EXPECT_EQ(solver.solve(problem, &s), QpStatus::kNotPositiveDefinite);
  EXPECT_EQ(solver.info().failed_stage, 1);
  EXPECT_TRUE(testing::allFinite(s));
}

TEST(RiccatiSolver, MismatchedDimensionsAreReported) {
  LqProblem problem(LqDimensions::uniform(4, 3, 2, 1));
  RiccatiSolver solver(LqDimensions::uniform(5, 3, 2, 1));
  LqSolution s(LqDimensions::uniform(5, 3, 2, 1));
  EXPECT_EQ(solver.solve(problem, &s), QpStatus::kInvalidDimensions);

  LqProblem resized(LqDimensions::uniform(5, 3, 2, 1));
  resized.stage(2).B.resize(3, 3);  // user replaced a matrix with a wrong-sized one
  EXPECT_EQ(solver.solve(resized, &s), QpStatus::kInvalidDimensions);
}

TEST(RiccatiSolver, SolveDoesNotAllocate) {
  std::mt19937 rng(51);
  LqProblem problem(LqDimensions::uniform(67, 24, 24, 16));
  fillRandomLqProblem(varyingConstraints(67, 16, rng), rng, &problem);
  RiccatiSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions());
  ASSERT_EQ(solver.solve(problem, &s), QpStatus::kSuccess);
  // New data and a different constraint pattern, same dimensions: still no allocation.
  fillRandomLqProblem(varyingConstraints(67, 16, rng), rng, &problem);
  long allocations = 0;
  QpStatus status;
  {
    testing::AllocationCounter counter;
    status = solver.solve(problem, &s);
    allocations = counter.count();
  }
  EXPECT_EQ(status, QpStatus::kSuccess);
  EXPECT_EQ(allocations, 0);
  {  // the regularization and failure paths too
    problem.stage(3).D().row(0).setZero();
    testing::AllocationCounter counter;
    status = solver.solve(problem, &s);
    allocations = counter.count();
  }
  EXPECT_EQ(status, QpStatus::kRankDeficientConstraints);
  EXPECT_EQ(allocations, 0);
}

TEST(RiccatiSolver, RegularizationPathDoesNotAllocate) {
  std::mt19937 rng(52);
  LqProblem problem(LqDimensions::uniform(6, 3, 2, 1));
  fillRandomLqProblem({0, 1, 0, 0, 0, 0}, rng, &problem);
  problem.stage(5).R.setZero();
  problem.stage(5).S.setZero();
  problem.stage(5).B.setZero();
  RiccatiSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions());
  long allocations = 0;
  QpStatus status;
  {
    testing::AllocationCounter counter;
    status = solver.solve(problem, &s);
    allocations = counter.count();
  }
  EXPECT_EQ(status, QpStatus::kRegularized);
  EXPECT_EQ(allocations, 0);
}

TEST(RiccatiSolver, GainsCanBeSkippedWithoutChangingTheStep) {
  LqProblem problem = makeTrotShapedLqProblem(13);
  RiccatiSolver solver(problem.dimensions());
  LqSolution a(problem.dimensions()), b(problem.dimensions());
  ASSERT_EQ(solver.solve(problem, &a), QpStatus::kSuccess);
  solver.setComputeFeedbackGains(false);
  ASSERT_EQ(solver.solve(problem, &b), QpStatus::kSuccess);
  EXPECT_EQ(maxRelativeError(a.du, b.du), 0.0);
  EXPECT_EQ(maxRelativeError(a.nu, b.nu), 0.0);
  EXPECT_EQ(b.K[5].norm(), 0.0);  // untouched since construction
}

// The phases called one by one give the same result as solve().
// Projection split over two threads, each with its own scratch (as the SQP runs it), gives
// bit-identical results to solve().
TEST(RiccatiSolver, PerStageProjectionOnTwoThreadsMatchesSolve) {
  LqProblem problem = makeTrotShapedLqProblem(21);
  RiccatiSolver reference(problem.dimensions()), split(problem.dimensions());
  LqSolution a(problem.dimensions()), b(problem.dimensions());
  ASSERT_EQ(reference.solve(problem, &a), QpStatus::kSuccess);
  RiccatiSolver::Stages stages = split.stages();
  ASSERT_EQ(stages.checkDimensions(problem), QpStatus::kSuccess);
  std::vector<QpStatus> status(static_cast<std::size_t>(problem.horizon()), QpStatus::kSuccess);
  auto work = [&](int first) {
    ProjectionScratch scratch = stages.makeProjectionScratch();
    for (int k = first; k < problem.horizon(); k += 2) {
      status[static_cast<std::size_t>(k)] = stages.projectStage(problem, k, scratch);
    }
  };
  std::thread t0(work, 0), t1(work, 1);
  t0.join();
  t1.join();
  for (QpStatus s : status) EXPECT_EQ(s, QpStatus::kSuccess);
  ASSERT_EQ(split.riccatiRecursion(problem, &b), QpStatus::kSuccess);
  ASSERT_EQ(split.recoverSolution(problem, &b), QpStatus::kSuccess);
  for (int k = 0; k < problem.horizon(); ++k) {
    EXPECT_EQ(a.du[k], b.du[k]) << k;
    EXPECT_EQ(a.K[k], b.K[k]) << k;
    EXPECT_EQ(a.nu[k], b.nu[k]) << k;
  }
  EXPECT_EQ(a.dx.back(), b.dx.back());
  // A rank-deficient stage is reported through reportFailure.
  problem.stage(5).D().row(1) = problem.stage(5).D().row(0);
  ProjectionScratch scratch = stages.makeProjectionScratch();
  const QpStatus s = stages.projectStage(problem, 5, scratch);
  EXPECT_EQ(s, QpStatus::kRankDeficientConstraints);
  EXPECT_EQ(stages.reportFailure(s, 5), QpStatus::kRankDeficientConstraints);
  EXPECT_EQ(split.info().failed_stage, 5);
}

TEST(RiccatiSolver, PhasesComposeToSolve) {
  LqProblem problem = makeTrotShapedLqProblem(12);
  RiccatiSolver solver(problem.dimensions());
  LqSolution a(problem.dimensions()), b(problem.dimensions());
  ASSERT_EQ(solver.solve(problem, &a), QpStatus::kSuccess);
  ASSERT_EQ(solver.projectConstraints(problem), QpStatus::kSuccess);
  ASSERT_EQ(solver.riccatiRecursion(problem, &b), QpStatus::kSuccess);
  ASSERT_EQ(solver.recoverSolution(problem, &b), QpStatus::kSuccess);
  EXPECT_EQ(maxRelativeError(a.du, b.du), 0.0);
  EXPECT_EQ(maxRelativeError(a.K, b.K), 0.0);
}

}  // namespace
}  // namespace legged_nmpc
