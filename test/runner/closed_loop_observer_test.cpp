/// ClosedLoopObserver: a viewer or teleoperation front end watches every step of a run and may
/// drive the robot. Watching alone must not change a lockstep run (bit-identical samples); a
/// request must act (a push moves the robot, a command is tracked, stop ends the run).

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "legged_nmpc/runner/closed_loop.h"
#include "legged_nmpc/sim/mujoco_sim.h"

namespace legged_nmpc {
namespace {

ClosedLoopConfig standConfig(double duration) {
  ClosedLoopConfig c = loadClosedLoopConfig(
      ClosedLoopFiles::fromRoot(LEGGED_NMPC_SOURCE_DIR),
      std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/scenarios/stand.yaml");
  c.scenario.duration = duration;
  return c;
}

// Counts the steps and checks it sees the loop's own state; asks for nothing.
class Watcher : public ClosedLoopObserver {
 public:
  void afterStep(const ClosedLoop& loop, const RunSample& sample,
                 ClosedLoopRequest* request) override {
    ++steps;
    EXPECT_DOUBLE_EQ(sample.t, loop.sim().time());
    EXPECT_TRUE(request->gait.empty());
  }
  int steps = 0;
};

TEST(ClosedLoopObserver, WatchingDoesNotChangeTheRun) {
  const ClosedLoopConfig config = standConfig(1.0);
  ClosedLoop plain(config), watched(config);
  const ClosedLoopResult a = plain.run();
  Watcher watcher;
  const ClosedLoopResult b = watched.run("", &watcher);
  EXPECT_EQ(watcher.steps, 1000);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_EQ(a.samples[i].p_WB, b.samples[i].p_WB) << "step " << i;
    ASSERT_EQ(a.samples[i].v_est, b.samples[i].v_est) << "step " << i;
  }
  EXPECT_EQ(metricsToJson(a.metrics).substr(0, 40), metricsToJson(b.metrics).substr(0, 40));
}

// At 0.5 s: a 200 N, 0.1 s lateral push (20 N s on 52 kg: ~0.38 m/s, less what the feet's
// friction takes back during the push); at 1.0 s: stop.
class Pusher : public ClosedLoopObserver {
 public:
  void afterStep(const ClosedLoop& loop, const RunSample& sample,
                 ClosedLoopRequest* request) override {
    if (std::abs(sample.t - 0.5) < 1e-9) {
      request->push_force = Eigen::Vector3d(0.0, 200.0, 0.0);
      request->push_duration = 0.1;
    }
    if (sample.t > 0.5 && sample.t < 0.7) max_vy = std::max(max_vy, sample.v_WB.y());
    if (sample.t >= 1.0 - 1e-9) request->stop = true;
  }
  double max_vy = 0.0;
};

TEST(ClosedLoopObserver, APushRequestPushesAndStopEndsTheRun) {
  ClosedLoop loop(standConfig(5.0));
  Pusher pusher;
  const ClosedLoopResult r = loop.run("", &pusher);
  EXPECT_NEAR(r.samples.back().t, 1.0, 1e-9);  // stopped at 1 s of the 5
  EXPECT_FALSE(r.metrics.fell) << r.metrics.fall_reason;
  EXPECT_GT(pusher.max_vy, 0.1);  // a standing robot without the push stays below 0.01 m/s
}

}  // namespace
}  // namespace legged_nmpc
