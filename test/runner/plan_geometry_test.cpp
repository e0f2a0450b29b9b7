/// The plan as the viewer draws it (runner/plan_geometry.h), checked against the simulator
/// on a standing robot: the planned feet at t_0 are where MuJoCo's feet are, the planned base
/// is where the base is, the first interval's forces carry the robot's weight, and the support
/// polygon goes around the four stance feet. And in a trot the swing feet's paths leave the
/// floor while the stance feet stay put.

#include <gtest/gtest.h>

#include <string>

#include "legged_nmpc/runner/closed_loop.h"
#include "legged_nmpc/runner/plan_geometry.h"
#include "legged_nmpc/sim/mujoco_sim.h"

namespace legged_nmpc {
namespace {

ClosedLoopConfig config(const std::string& scenario, double duration) {
  ClosedLoopConfig c = loadClosedLoopConfig(
      ClosedLoopFiles::fromRoot(LEGGED_NMPC_SOURCE_DIR),
      std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/scenarios/" + scenario);
  c.scenario.duration = duration;
  return c;
}

// Takes the plan at time `at` and stops the run.
class PlanGrabber : public ClosedLoopObserver {
 public:
  explicit PlanGrabber(double at) : at_(at) {}
  void afterStep(const ClosedLoop& loop, const RunSample& sample,
                 ClosedLoopRequest* request) override {
    if (sample.t < at_ - 1e-9) return;
    RobotData data(loop.model());
    computePlanGeometry(loop.model(), loop.activePolicy(), &data, &plan);
    feet = loop.sim().footPositions();
    p_WB = loop.sim().base().p_WB;
    mass = loop.sim().totalMass();
    request->stop = true;
  }
  PlanGeometry plan;
  std::array<Eigen::Vector3d, 4> feet;
  Eigen::Vector3d p_WB;
  double mass = 0.0;

 private:
  double at_;
};

TEST(PlanGeometry, StandingPlanMatchesTheSimulatedRobot) {
  ClosedLoop loop(config("stand.yaml", 1.0));
  PlanGrabber grab(0.5);
  loop.run("", &grab);
  const PlanGeometry& p = grab.plan;
  ASSERT_TRUE(p.valid);
  const std::size_t nodes = loop.activePolicy().states.size();
  ASSERT_EQ(p.base_path.size(), nodes);
  Eigen::Vector3d total_force = Eigen::Vector3d::Zero();
  for (int leg = 0; leg < 4; ++leg) {
    const auto& path = p.foot_paths[static_cast<std::size_t>(leg)];
    ASSERT_EQ(path.size(), nodes);
    // The plan starts from a state measured at most one MPC period + latency earlier, and a
    // standing foot does not move: the planned and the simulated foot coincide (the foot
    // sphere's centre vs the site: both are the foot frame).
    EXPECT_LT((path.front() - grab.feet[static_cast<std::size_t>(leg)]).norm(), 0.01) << leg;
    EXPECT_LT((path.back() - path.front()).norm(), 0.01) << leg;  // stands the whole horizon
    EXPECT_TRUE(p.in_contact[static_cast<std::size_t>(leg)]);
    total_force += p.forces[static_cast<std::size_t>(leg)];
  }
  EXPECT_LT((p.base_path.front() - grab.p_WB).norm(), 0.01);
  EXPECT_NEAR(total_force.z(), grab.mass * 9.81, 0.05 * grab.mass * 9.81);
  EXPECT_LT(total_force.head<2>().norm(), 0.05 * grab.mass * 9.81);
  // Around the body: LF, RF, RH, LH.
  ASSERT_EQ(p.support_polygon.size(), 4u);
  EXPECT_EQ(p.support_polygon[0], p.foot_paths[0].front());
  EXPECT_EQ(p.support_polygon[1], p.foot_paths[1].front());
  EXPECT_EQ(p.support_polygon[2], p.foot_paths[3].front());
  EXPECT_EQ(p.support_polygon[3], p.foot_paths[2].front());
}

TEST(PlanGeometry, TrotPlanLiftsTheSwingFeet) {
  ClosedLoop loop(config("trot_in_place.yaml", 4.0));
  PlanGrabber grab(3.0);
  loop.run("", &grab);
  const PlanGeometry& p = grab.plan;
  ASSERT_TRUE(p.valid);
  // Over a 1 s horizon of a 0.7 s trot cycle every foot swings at least once.
  for (int leg = 0; leg < 4; ++leg) {
    double z_max = -1.0, z_min = 1.0;
    for (const Eigen::Vector3d& f : p.foot_paths[static_cast<std::size_t>(leg)]) {
      z_max = std::max(z_max, f.z());
      z_min = std::min(z_min, f.z());
    }
    EXPECT_GT(z_max - z_min, 0.03) << leg;
  }
  // A trot stands on a diagonal pair: two feet, LF+RH or RF+LH.
  EXPECT_EQ(p.support_polygon.size(), 2u);
  EXPECT_NE(p.in_contact[0], p.in_contact[1]);
  EXPECT_EQ(p.in_contact[0], p.in_contact[3]);
  for (int leg = 0; leg < 4; ++leg) {
    if (!p.in_contact[static_cast<std::size_t>(leg)]) {
      EXPECT_LT(p.forces[static_cast<std::size_t>(leg)].norm(), 1.0) << leg;
    }
  }
}

TEST(PlanGeometry, InvalidPolicyGivesNothingToDraw) {
  ClosedLoop loop(config("stand.yaml", 0.1));
  RobotData data(loop.model());
  PlanGeometry p;
  computePlanGeometry(loop.model(), Policy(10), &data, &p);
  EXPECT_FALSE(p.valid);
  EXPECT_TRUE(p.base_path.empty());
  EXPECT_TRUE(p.support_polygon.empty());
}

}  // namespace
}  // namespace legged_nmpc
