/// Acceptance tests of the locomotion OCP solved by the SQP (issue 4): stance with the ideal,
/// zero and all-ones guesses (paper §4.2), a 0.5 m/s trot plan, and a warm start. Both
/// centroidal model kinds.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "legged_nmpc/ocp/locomotion_plan.h"
#include "legged_nmpc/ocp/locomotion_problem.h"
#include "legged_nmpc/solver/sqp_solver.h"
#include "ocp/locomotion_test_setup.h"

namespace legged_nmpc {
namespace {

using test::AnymalSetup;

class LocomotionPlanTest : public ::testing::TestWithParam<CentroidalModelKind> {
 protected:
  TaskSettings task() const {
    TaskSettings t = AnymalSetup::get().task;
    t.centroidal_model = GetParam();
    return t;
  }
  static SqpSettings sqp(int iterations = 10) {
    SqpSettings s;
    s.max_iterations = iterations;
    s.num_threads = 1;
    return s;
  }
  static bool allFinite(const SqpResult& r) {
    bool ok = true;
    for (const auto& x : r.x) ok = ok && x.allFinite();
    for (const auto& u : r.u) ok = ok && u.allFinite();
    return ok;
  }
  const char* kind() const {
    return GetParam() == CentroidalModelKind::kSingleRigidBody ? "srbd" : "full";
  }
};

TEST_P(LocomotionPlanTest, StanceFromTheIdealGuess) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  const StateVector x0 = problem.standingState();
  problem.setup(0.0, x0, ModeSchedule(), VelocityCommand{});
  std::vector<Eigen::VectorXd> xg, ug;
  problem.idealGuess(x0, &xg, &ug);
  SqpSolver solver(problem, sqp());
  const SqpResult& r = solver.solve(x0, xg, ug);
  const PlanSummary s = summarizePlan(problem, r);
  std::printf("[%s] stance ideal guess: %s after %d iterations, theta %.3g, normal forces "
              "%.4f..%.4f N (mg/4 = %.4f), max tangential %.3g N, max |v_j| %.3g rad/s\n",
              kind(), to_string(r.status).c_str(), r.iterations, r.constraint_violation,
              s.min_normal_force, s.max_normal_force, problem.mass() * 9.81 / 4,
              s.max_tangential_force, s.max_joint_velocity);
  EXPECT_EQ(r.status, SqpStatus::kConverged);
  EXPECT_LE(r.iterations, 2);
  const double quarter = problem.mass() * 9.81 / 4.0;
  EXPECT_NEAR(s.min_normal_force, quarter, 0.01 * quarter);
  EXPECT_NEAR(s.max_normal_force, quarter, 0.01 * quarter);
  EXPECT_LT(s.max_tangential_force, 1.0);
  EXPECT_LT(s.max_joint_velocity, 1e-3);
  EXPECT_LT(r.constraint_violation, 1e-6);
}

TEST_P(LocomotionPlanTest, StanceFromZeroAndAllOnesGuesses) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  const StateVector x0 = problem.standingState();
  problem.setup(0.0, x0, ModeSchedule(), VelocityCommand{});
  SqpSolver solver(problem, sqp(50));
  const int n = problem.horizon();
  std::vector<Eigen::VectorXd> xg(n + 1, Eigen::VectorXd::Zero(24)), ug(n, Eigen::VectorXd::Zero(24));
  const SqpResult& zero = solver.solve(x0, xg, ug);
  std::printf("[%s] stance zero guess: %s after %d iterations, theta %.3g\n", kind(),
              to_string(zero.status).c_str(), zero.iterations, zero.constraint_violation);
  EXPECT_EQ(zero.status, SqpStatus::kConverged);
  EXPECT_TRUE(allFinite(zero));
  std::fill(xg.begin(), xg.end(), Eigen::VectorXd::Ones(24));
  std::fill(ug.begin(), ug.end(), Eigen::VectorXd::Ones(24));
  const SqpResult& ones = solver.solve(x0, xg, ug);
  std::printf("[%s] stance all-ones guess: %s after %d iterations, theta %.3g\n", kind(),
              to_string(ones.status).c_str(), ones.iterations, ones.constraint_violation);
  EXPECT_TRUE(ones.status == SqpStatus::kConverged || ones.status == SqpStatus::kLineSearchFailed)
      << to_string(ones.status);
  EXPECT_TRUE(allFinite(ones));
}

TEST_P(LocomotionPlanTest, TrotForwardFromStanding) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  const StateVector x0 = problem.standingState();
  const GaitSchedule gaits(a.gaits, "trot", 0.0);
  const VelocityCommand command{0.5, 0.0, 0.0};
  problem.setup(0.0, x0, gaits.modeSchedule(0.0, 1.0), command);
  std::vector<Eigen::VectorXd> xg, ug;
  problem.standingGaitGuess(x0, &xg, &ug);
  SqpSolver solver(problem, sqp(10));
  const SqpResult& r = solver.solve(x0, xg, ug);
  const PlanSummary s = summarizePlan(problem, r);
  std::printf("[%s] trot 0.5 m/s: %s after %d iterations, theta %.3g, max stance foot speed "
              "%.3g m/s, max swing force %.3g N, min friction margin %.3f N, final v_com x "
              "%.4f m/s, apex error %.4f m\n",
              kind(), to_string(r.status).c_str(), r.iterations, r.constraint_violation,
              s.max_stance_foot_speed, s.max_swing_force, s.min_friction_margin,
              s.final_com_velocity.x(), s.max_apex_error);
  EXPECT_EQ(r.status, SqpStatus::kConverged);
  EXPECT_LE(s.max_stance_foot_speed, 1e-6);
  EXPECT_EQ(s.max_swing_force, 0.0);
  EXPECT_GE(s.min_friction_margin, 0.0);
  EXPECT_NEAR(s.final_com_velocity.x(), 0.5, 0.05);
  EXPECT_GT(s.num_apexes, 0);
  EXPECT_LE(s.max_apex_error, 0.01);

  // Warm start: shift the converged plan by one node and re-solve.
  const double t1 = problem.nodeTime(1);
  const Eigen::VectorXd x1 = r.x[1];
  const SqpResult previous = r;
  problem.setup(t1, x1, gaits.modeSchedule(t1, t1 + 1.0), command);
  shiftGuess(problem, previous, &xg, &ug);
  const SqpResult& warm = solver.solve(x1, xg, ug);
  std::printf("[%s] warm start after a shift of %.4f s: %s after %d iterations\n", kind(), t1,
              to_string(warm.status).c_str(), warm.iterations);
  EXPECT_EQ(warm.status, SqpStatus::kConverged);
  EXPECT_LE(warm.iterations, 2);
}

INSTANTIATE_TEST_SUITE_P(Kinds, LocomotionPlanTest,
                         ::testing::Values(CentroidalModelKind::kSingleRigidBody,
                                           CentroidalModelKind::kFullCentroidal),
                         [](const auto& info) {
                           return info.param == CentroidalModelKind::kSingleRigidBody ? "Srbd"
                                                                                      : "Full";
                         });

}  // namespace
}  // namespace legged_nmpc
