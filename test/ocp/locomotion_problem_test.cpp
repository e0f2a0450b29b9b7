#include "legged_nmpc/ocp/locomotion_problem.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <random>

#include "allocation_counter.h"
#include "ocp/locomotion_test_setup.h"

namespace legged_nmpc {
namespace {

using test::AnymalSetup;
using test::numericalJacobian;
using test::relativeError;

ModeSchedule trotSchedule(double t0, double horizon) {
  const AnymalSetup& a = AnymalSetup::get();
  GaitSchedule gaits(a.gaits, "trot", 0.0);
  return gaits.modeSchedule(t0, t0 + horizon);
}

// Element-wise copies of the constraint views. Why not Eigen::MatrixXd(stage.D()): the views of
// lq_problem.h are Blocks declared InnerPanel (contiguous), which they are not when nc < nc_max,
// so Eigen's linear copy reads the wrong elements; a sub-block of them is indexed by (i, j).
Eigen::MatrixXd constraintC(const LqStage& s) { return s.C().topRows(s.numConstraints()); }
Eigen::MatrixXd constraintD(const LqStage& s) { return s.D().topRows(s.numConstraints()); }
Eigen::VectorXd constraintE(const LqStage& s) { return s.e().head(s.numConstraints()); }

struct Point {
  StateVector x;
  InputVector u;
};

// A random point near standing with forces in the cone and moving joints.
Point randomPoint(const LocomotionProblem& problem, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Point p;
  p.x = problem.standingState(0.1, -0.2, 0.3);
  for (int i = 0; i < kStateDim; ++i) p.x(i) += 0.1 * uni(rng);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    p.u.segment<3>(input_index::contactForce(leg)) << 15.0 * uni(rng), 15.0 * uni(rng),
        120.0 + 20.0 * uni(rng);
  }
  for (int j = 0; j < kNumJoints; ++j) p.u(input_index::kJointVelocities + j) = 0.8 * uni(rng);
  return p;
}

class LocomotionProblemTest : public ::testing::TestWithParam<CentroidalModelKind> {
 protected:
  TaskSettings task(BarrierCurvature curvature = BarrierCurvature::kGaussNewton) const {
    TaskSettings t = AnymalSetup::get().task;
    t.centroidal_model = GetParam();
    t.friction_cone_curvature = curvature;
    return t;
  }
};

TEST_P(LocomotionProblemTest, DimensionsAndGridAreFixed) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  EXPECT_EQ(problem.horizon(), 67);
  EXPECT_EQ(problem.stateDim(), 24);
  EXPECT_EQ(problem.inputDim(), 24);
  EXPECT_EQ(problem.maxEqualityConstraints(), 16);
  for (double t0 : {0.0, 0.123, 0.5, 1.31}) {
    problem.setup(t0, problem.standingState(), trotSchedule(t0, 1.0), VelocityCommand{0.5, 0, 0});
    EXPECT_EQ(problem.horizon(), 67);
    EXPECT_DOUBLE_EQ(problem.nodeTime(0), t0);
    EXPECT_NEAR(problem.nodeTime(67), t0 + 1.0, 1e-12);
    for (double s : trotSchedule(t0, 1.0).switchTimes(t0 + 1e-3, t0 + 1.0 - 1e-3)) {
      bool found = false;
      for (int k = 0; k <= 67; ++k) found = found || problem.nodeTime(k) == s;
      EXPECT_TRUE(found) << "switch " << s << " is not a node (t0 = " << t0 << ")";
    }
  }
}

TEST_P(LocomotionProblemTest, ConstraintRowsPerMode) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  problem.setup(0.0, problem.standingState(), trotSchedule(0.0, 1.0), VelocityCommand{});
  auto ws = problem.makeWorkspace();
  LqStage stage(24, 24, 24, problem.maxEqualityConstraints());
  StageEvaluation value;
  std::vector<Eigen::VectorXd> x, u;
  problem.idealGuess(problem.standingState(), &x, &u);
  for (int k = 0; k < problem.horizon(); ++k) {
    ASSERT_TRUE(problem.approximateStage(k, x[k], u[k], x[k + 1], *ws, &stage, &value));
    const ContactFlags c = problem.contactFlags(k);
    EXPECT_EQ(c.numStance(), 2) << "trot has two feet in contact at every time, k = " << k;
    EXPECT_EQ(stage.numConstraints(), 14);
    // D has full row rank.
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(constraintD(stage));
    EXPECT_GT(svd.singularValues().minCoeff(), 1e-3) << c.name();
  }
  ModeSchedule stance;
  problem.setup(0.0, problem.standingState(), stance, VelocityCommand{});
  ASSERT_TRUE(problem.approximateStage(3, x[3], u[3], x[4], *ws, &stage, &value));
  EXPECT_EQ(stage.numConstraints(), 12);
}

// The RK4 row-range claim: rows outside 3..11 of df/ds are zero for every (s, u).
TEST_P(LocomotionProblemTest, DfdsRowsOutsideRangeAreZero) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  CentroidalDynamics dyn(problem.dynamicsParameters(), GetParam());
  std::mt19937 rng(7);
  StateVector f;
  StateMatrix dfds;
  StateInputMatrix dfdu;
  for (int trial = 0; trial < 50; ++trial) {
    const Point p = randomPoint(problem, rng);
    dyn.linearize(p.x, p.u, f, dfds, dfdu);
    EXPECT_EQ(dfds.topRows(kCentroidalDfdsRowBegin).cwiseAbs().maxCoeff(), 0.0);
    const int end = kCentroidalDfdsRowBegin + kCentroidalDfdsRowCount;
    EXPECT_EQ(dfds.bottomRows(kStateDim - end).cwiseAbs().maxCoeff(), 0.0);
  }
}

// RK4 through the adapter with the constant-rows flag (full Jacobians once, then only the
// varying rows) gives exactly what it gives without the flag (full Jacobians at every stage).
TEST_P(LocomotionProblemTest, Rk4WithTheConstantRowsFlagEqualsTheFullLinearization) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  CentroidalDynamics dyn_flag(problem.dynamicsParameters(), GetParam());
  CentroidalDynamics dyn_full(problem.dynamicsParameters(), GetParam());
  CentroidalRk4 rk4_flag, rk4_full;
  bool written = false;
  std::mt19937 rng(8);
  for (int trial = 0; trial < 5; ++trial) {
    const Point p = randomPoint(problem, rng);
    StateVector next_flag, next_full;
    StateMatrix A_flag, A_full;
    StateInputMatrix B_flag, B_full;
    CentroidalRk4Adapter with_flag{&dyn_flag, &written};
    CentroidalRk4Adapter without{&dyn_full};
    rk4_flag.stepWithSensitivities(with_flag, p.x, p.u, 0.015, &next_flag, &A_flag, &B_flag);
    rk4_full.stepWithSensitivities(without, p.x, p.u, 0.015, &next_full, &A_full, &B_full);
    EXPECT_TRUE(written);
    EXPECT_EQ(next_flag, next_full);
    EXPECT_EQ(A_flag, A_full);
    EXPECT_EQ(B_flag, B_full);
  }
}

// Every derivative of approximateStage against central finite differences.
TEST_P(LocomotionProblemTest, StageDerivativesMatchFiniteDifferences) {
  const AnymalSetup& a = AnymalSetup::get();
  // task.yaml's swing position error gain is on, so C includes its k_p ∂z_WF/∂s rows.
  ASSERT_GT(task().swing.position_error_gain, 0.0);
  for (BarrierCurvature curvature : {BarrierCurvature::kExact, BarrierCurvature::kGaussNewton}) {
    LocomotionProblem problem(a.model, a.legs, task(curvature));
    problem.setup(0.2, problem.standingState(), trotSchedule(0.2, 1.0),
                  VelocityCommand{0.4, 0.1, 0.2});
    auto ws = problem.makeWorkspace();
    std::mt19937 rng(42);
    const int n = problem.horizon();
    for (int k : {0, 5, 17, 33, n - 1}) {
      const Point p = randomPoint(problem, rng);
      const Point next = randomPoint(problem, rng);
      const Eigen::VectorXd x = p.x, u = p.u, xn = next.x;
      LqStage stage(24, 24, 24, 16);
      StageEvaluation value;
      ASSERT_TRUE(problem.approximateStage(k, x, u, xn, *ws, &stage, &value));
      LqStage st(24, 24, 24, 16);
      auto stageAt = [&](const Eigen::VectorXd& xx, const Eigen::VectorXd& uu) -> const LqStage& {
        StageEvaluation v;
        EXPECT_TRUE(problem.approximateStage(k, xx, uu, xn, *ws, &st, &v));
        return st;
      };
      auto costAt = [&](const Eigen::VectorXd& xx, const Eigen::VectorXd& uu) {
        StageEvaluation v;
        EXPECT_TRUE(problem.evaluateStage(k, xx, uu, xn, *ws, &v));
        return v.cost;
      };
      auto wrtX = [&](auto g) {
        return numericalJacobian([&](const Eigen::VectorXd& xx) { return g(xx, u); }, x);
      };
      auto wrtU = [&](auto g) {
        return numericalJacobian([&](const Eigen::VectorXd& uu) { return g(x, uu); }, u);
      };
      auto b = [&](const Eigen::VectorXd& xx, const Eigen::VectorXd& uu) -> Eigen::VectorXd {
        return stageAt(xx, uu).b;
      };
      auto e = [&](const Eigen::VectorXd& xx, const Eigen::VectorXd& uu) -> Eigen::VectorXd {
        return constraintE(stageAt(xx, uu));
      };
      auto q = [&](const Eigen::VectorXd& xx, const Eigen::VectorXd& uu) -> Eigen::VectorXd {
        return stageAt(xx, uu).q;
      };
      auto r = [&](const Eigen::VectorXd& xx, const Eigen::VectorXd& uu) -> Eigen::VectorXd {
        return stageAt(xx, uu).r;
      };
      auto c = [&](const Eigen::VectorXd& xx, const Eigen::VectorXd& uu) -> Eigen::VectorXd {
        return Eigen::VectorXd::Constant(1, costAt(xx, uu));
      };
      SCOPED_TRACE("stage " + std::to_string(k) + " contacts " +
                   problem.contactFlags(k).name() + " curvature " +
                   std::to_string(static_cast<int>(curvature)));
      EXPECT_LT(relativeError(stage.A, wrtX(b)), 1e-6) << "A";
      EXPECT_LT(relativeError(stage.B, wrtU(b)), 1e-6) << "B";
      EXPECT_LT(relativeError(stage.q.transpose(), wrtX(c)), 1e-6) << "q";
      EXPECT_LT(relativeError(stage.r.transpose(), wrtU(c)), 1e-6) << "r";
      EXPECT_LT(relativeError(constraintC(stage), wrtX(e)), 1e-6) << "C";
      EXPECT_LT(relativeError(constraintD(stage), wrtU(e)), 1e-6) << "D";
      // Q: tracking + joint position barrier, both exact (the barrier's constraint is linear).
      EXPECT_LT(relativeError(stage.Q, wrtX(q)), 1e-6) << "Q";
      EXPECT_EQ(stage.S.cwiseAbs().maxCoeff(), 0.0);
      EXPECT_LT(relativeError(Eigen::MatrixXd::Zero(24, 24), wrtU(q)), 1e-6) << "S (zero)";
      const Eigen::MatrixXd R_fd = wrtU(r);
      if (curvature == BarrierCurvature::kExact) {
        EXPECT_LT(relativeError(stage.R, R_fd), 1e-6) << "R (exact curvature)";
      } else {
        // Gauss-Newton drops B'·∇²h ⪰ 0: the exact Hessian minus R is PSD.
        const Eigen::MatrixXd diff = 0.5 * (R_fd + R_fd.transpose()) - stage.R;
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(diff);
        EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-6) << "R (Gauss-Newton)";
      }
      // The value reported with the approximation equals evaluateStage's.
      StageEvaluation v2;
      ASSERT_TRUE(problem.evaluateStage(k, x, u, xn, *ws, &v2));
      EXPECT_NEAR(value.cost, v2.cost, 1e-12 * std::max(1.0, std::abs(v2.cost)));
      EXPECT_NEAR(value.dynamics_defect_sq, v2.dynamics_defect_sq, 1e-9);
      EXPECT_NEAR(value.equality_sq, v2.equality_sq, 1e-9);
    }
  }
}

TEST_P(LocomotionProblemTest, TerminalIsTheStateCostWithTheSameQ) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  problem.setup(0.0, problem.standingState(), trotSchedule(0.0, 1.0), VelocityCommand{0.5, 0, 0});
  auto ws = problem.makeWorkspace();
  std::mt19937 rng(3);
  const Eigen::VectorXd x = randomPoint(problem, rng).x;
  LqTerminal terminal(24);
  StageEvaluation value;
  ASSERT_TRUE(problem.approximateTerminal(x, *ws, &terminal, &value));
  const Eigen::VectorXd Qd = problem.trackingCost().stateWeights();
  EXPECT_LT(relativeError(terminal.Q, Eigen::MatrixXd(Qd.asDiagonal())), 1e-15);
  const Eigen::VectorXd g = numericalJacobian(
      [&](const Eigen::VectorXd& xx) {
        StageEvaluation v;
        EXPECT_TRUE(problem.evaluateTerminal(xx, *ws, &v));
        return Eigen::VectorXd::Constant(1, v.cost);
      },
      x).transpose();
  EXPECT_LT(relativeError(terminal.q, g), 1e-6);
  EXPECT_EQ(value.dynamics_defect_sq, 0.0);
  EXPECT_EQ(value.equality_sq, 0.0);
}

TEST_P(LocomotionProblemTest, NonFiniteInputsReturnFalse) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  auto ws = problem.makeWorkspace();
  Eigen::VectorXd x = problem.standingState();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(24);
  u(2) = std::numeric_limits<double>::quiet_NaN();
  LqStage stage(24, 24, 24, 16);
  StageEvaluation value;
  EXPECT_FALSE(problem.approximateStage(0, x, u, x, *ws, &stage, &value));
  EXPECT_FALSE(problem.evaluateStage(0, x, u, x, *ws, &value));
  x(5) = std::numeric_limits<double>::infinity();
  LqTerminal terminal(24);
  EXPECT_FALSE(problem.approximateTerminal(x, *ws, &terminal, &value));
  EXPECT_FALSE(problem.evaluateTerminal(x, *ws, &value));
  EXPECT_FALSE(problem.evaluateStage(0, Eigen::VectorXd::Zero(23), u, x, *ws, &value));
}

TEST_P(LocomotionProblemTest, HotCallsDoNotAllocate) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  const ModeSchedule modes = trotSchedule(0.3, 1.0);
  problem.setup(0.3, problem.standingState(), modes, VelocityCommand{0.5, 0, 0.1});
  auto ws = problem.makeWorkspace();
  std::mt19937 rng(11);
  const Point p = randomPoint(problem, rng);
  const Eigen::VectorXd x = p.x, u = p.u;
  LqStage stage(24, 24, 24, 16);
  LqTerminal terminal(24);
  StageEvaluation value;
  bool ok = true;
  {
    testing::AllocationCounter counter;
    for (int k = 0; k < problem.horizon(); ++k) {
      ok = problem.approximateStage(k, x, u, x, *ws, &stage, &value) && ok;
      ok = problem.evaluateStage(k, x, u, x, *ws, &value) && ok;
    }
    ok = problem.approximateTerminal(x, *ws, &terminal, &value) && ok;
    ok = problem.evaluateTerminal(x, *ws, &value) && ok;
    problem.setup(0.31, p.x, modes, VelocityCommand{0.5, 0, 0.1});
    EXPECT_EQ(counter.count(), 0) << "approximateStage/evaluateStage/setup allocated";
  }
  EXPECT_TRUE(ok);
}

// A setup with a command ramp (the MPC's acceleration-limited command, here a full reversal of
// v_x and ω_z, both ramps running over the whole horizon) allocates nothing either, and the
// node references follow the ramp.
TEST_P(LocomotionProblemTest, ARampedSetupDoesNotAllocateAndItsReferencesFollowTheRamp) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  const ModeSchedule modes = trotSchedule(0.3, 1.0);
  const CommandRamp ramp{{1.0, 0.0, 1.0}, {-1.0, 0.0, -1.0}, {1.5, 1.5}};
  problem.setup(0.3, problem.standingState(), modes, ramp);
  {
    testing::AllocationCounter counter;
    problem.setup(0.31, problem.standingState(), modes, ramp);
    EXPECT_EQ(counter.count(), 0) << "setup with a command ramp allocated";
  }
  for (int k = 0; k <= problem.horizon(); ++k) {
    const StateVector& s = problem.stateReference(k);
    const VelocityCommand v = ramp.at(problem.nodeTime(k) - 0.31);
    const double yaw = s(state_index::kBaseOrientation);
    EXPECT_NEAR(s(state_index::kComVelocity), std::cos(yaw) * v.forward, 1e-12) << k;
    EXPECT_NEAR(s(state_index::kComVelocity + 1), std::sin(yaw) * v.forward, 1e-12) << k;
  }
  EXPECT_THROW(problem.setup(0.32, problem.standingState(), modes,
                             CommandRamp{{}, {1.0, 0.0, 0.0}, {0.0, 1.0}}),
               std::invalid_argument);
}

TEST_P(LocomotionProblemTest, IdealGuessIsStandingWithQuarterWeight) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  std::vector<Eigen::VectorXd> x, u;
  problem.idealGuess(problem.standingState(), &x, &u);
  ASSERT_EQ(x.size(), 68u);
  ASSERT_EQ(u.size(), 67u);
  const double quarter = problem.mass() * 9.81 / 4.0;
  for (const auto& uk : u) {
    for (int leg = 0; leg < 4; ++leg) {
      EXPECT_DOUBLE_EQ(uk(input_index::contactForce(leg) + 2), quarter);
    }
    EXPECT_EQ(uk.tail<12>().norm(), 0.0);
  }
  const StateVector s = problem.standingState();
  EXPECT_EQ(s.head<6>().norm(), 0.0);
  EXPECT_DOUBLE_EQ(s(state_index::kBasePosition + 2), a.legs.nominal_base_height);
  EXPECT_EQ((s.tail<12>() - a.legs.default_joint_positions).norm(), 0.0);
  // At the standing state the feet are 2.1 mm above z = 0 (the foot frame, not the sole).
  EXPECT_NEAR(problem.nominalFootHeight(), 0.0021, 5e-4);
}

TEST_P(LocomotionProblemTest, SwingReferencesOnlyOnSwingLegs) {
  const AnymalSetup& a = AnymalSetup::get();
  LocomotionProblem problem(a.model, a.legs, task());
  problem.setup(0.0, problem.standingState(), trotSchedule(0.0, 1.0), VelocityCommand{});
  double max_vz = 0.0;
  for (int k = 0; k < problem.horizon(); ++k) {
    for (int leg = 0; leg < 4; ++leg) {
      const double vz = problem.swingVelocityReference(k)(leg);
      if (problem.contactFlags(k).inContact(leg)) {
        EXPECT_EQ(vz, 0.0);
      }
      max_vz = std::max(max_vz, std::abs(vz));
    }
  }
  EXPECT_GT(max_vz, 0.1);
  // A swing that lifts off at a node starts with the lift-off velocity.
  EXPECT_NEAR(problem.swingVelocityReference(0)(1), 0.2, 1e-12);  // RF swings first in trot
}

// The swing rows use both references of the planner at the node time, the touchdown height is
// the lowest stance foot at t0, and the residual of a swing foot that is off its profile is
// e_zᵀ v − (v^REF + k_p (z^REF − z_WF)).
TEST_P(LocomotionProblemTest, SwingPositionFeedbackAndMeasuredGround) {
  const AnymalSetup& a = AnymalSetup::get();
  TaskSettings settings = task();
  settings.swing.position_error_gain = 20.0;
  LocomotionProblem problem(a.model, a.legs, settings);
  CentroidalDynamics dyn(a.model, a.legs, GetParam());
  // Standing 4 mm above the nominal height with LF's knee bent a little: LF's foot is higher
  // than RH's, the other stance foot of trot's first phase (LF_RH).
  StateVector x = problem.standingState();
  x(state_index::kBasePosition + 2) += 0.004;
  x(state_index::jointPositions(0) + 2) -= 0.05;
  constexpr int kLF = 0, kRF = 1, kRH = 3;
  const double z_lf = dyn.footPosition(x, kLF).z(), z_rh = dyn.footPosition(x, kRH).z();
  ASSERT_GT(z_lf, z_rh + 1e-3);
  EXPECT_NEAR(z_rh, problem.nominalFootHeight() + 0.004, 1e-9);
  // t0 = 0.1: RF has been in swing since 0 (it is planned from the ground, not its height).
  const double t0 = 0.1;
  problem.setup(t0, x, trotSchedule(0.0, 1.1), VelocityCommand{});
  EXPECT_DOUBLE_EQ(problem.groundHeight(), z_rh);
  const SwingPhase* rf = problem.swingPlanner().swingAt(kRF, t0);
  ASSERT_NE(rf, nullptr);
  EXPECT_DOUBLE_EQ(rf->liftoff_height, z_rh);
  EXPECT_DOUBLE_EQ(rf->touchdown_height, z_rh);
  // LF lifts off at 0.35 from where it stands and lands on the ground.
  const SwingPhase* lf = problem.swingPlanner().swingAt(kLF, 0.5);
  ASSERT_NE(lf, nullptr);
  EXPECT_DOUBLE_EQ(lf->liftoff_height, z_lf);
  EXPECT_DOUBLE_EQ(lf->touchdown_height, z_rh);
  for (int k = 0; k < problem.horizon(); ++k) {
    const double tk = problem.nodeTime(k);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (problem.contactFlags(k).inContact(leg)) continue;
      const SwingPhase* swing = problem.swingPlanner().swingAt(leg, problem.timeGrid().midpoint(k));
      ASSERT_NE(swing, nullptr);
      // Same profile, evaluated in two places: equal up to FMA contraction (a few ULP).
      EXPECT_NEAR(problem.swingPositionReference(k)(leg), swing->height(tk), 1e-15);
      EXPECT_NEAR(problem.swingVelocityReference(k)(leg), swing->velocity(tk), 1e-14);
    }
  }
  // Node 0: RF is at the ground, its profile 0.1 s into the swing well above it.
  const double z_ref = problem.swingPositionReference(0)(kRF);
  const double z_rf = dyn.footPosition(x, kRF).z();
  EXPECT_GT(z_ref - z_rf, 0.03);
  std::vector<Eigen::VectorXd> xs, us;
  problem.idealGuess(x, &xs, &us);
  auto ws = problem.makeWorkspace();
  LqStage stage(24, 24, 24, problem.maxEqualityConstraints());
  StageEvaluation value;
  ASSERT_TRUE(problem.approximateStage(0, xs[0], us[0], xs[1], *ws, &stage, &value));
  const Eigen::VectorXd e = constraintE(stage);
  ASSERT_EQ(e.size(), 14);
  // Rows: LF 0..2, RF 3..5 (force) and 6 (normal velocity), LH 7..9 and 10, RH 11..13.
  const double vz = dyn.footVelocity(xs[0], us[0], kRF).z();
  EXPECT_NEAR(e(6), vz - (problem.swingVelocityReference(0)(kRF) + 20.0 * (z_ref - z_rf)), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Kinds, LocomotionProblemTest, test::kModelKinds, test::modelKindName);

}  // namespace
}  // namespace legged_nmpc
