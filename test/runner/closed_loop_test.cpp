/// Acceptance tests of issue 5: the shipped scenarios in the lockstep closed loop (MuJoCo +
/// MPC + WBC, fixed latency), judged on physics outcomes only (no timings). The bars are the
/// issue's; they are not to be loosened.

#include "legged_nmpc/runner/closed_loop.h"
#include "legged_nmpc/common/config.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "legged_nmpc/runner/settings_check.h"
#include "legged_nmpc/sim/mujoco_sim.h"

namespace legged_nmpc {
namespace {

std::string source(const std::string& relative) {
  return std::string(LEGGED_NMPC_SOURCE_DIR) + "/" + relative;
}

// The scenario files: config/scenarios/, or the directory in the environment variable
// LEGGED_NMPC_TEST_SCENARIO_DIR (mutation testing: run these tests on altered copies of the
// scenarios, e.g. with the push removed, to see each behaviour assertion fail; said in the
// output whenever it is used).
std::string scenarioPath(const std::string& scenario) {
  const char* dir = std::getenv("LEGGED_NMPC_TEST_SCENARIO_DIR");
  if (dir != nullptr && *dir != '\0') {
    const std::string path = std::string(dir) + "/" + scenario + ".yaml";
    std::printf("LEGGED_NMPC_TEST_SCENARIO_DIR: scenario %s\n", path.c_str());
    return path;
  }
  return source("config/scenarios/" + scenario + ".yaml");
}

ClosedLoopConfig configOf(const std::string& scenario) {
  return loadClosedLoopConfig(ClosedLoopFiles::fromRoot(LEGGED_NMPC_SOURCE_DIR),
                              scenarioPath(scenario));
}

RunMetrics run(const std::string& scenario) {
  ClosedLoop loop(configOf(scenario));
  const RunMetrics m = loop.run().metrics;
  std::printf("%s\n%s", scenario.c_str(), metricsToJson(m).c_str());
  return m;
}

ClosedLoopResult runResult(const ClosedLoopConfig& config, const std::string& name) {
  ClosedLoop loop(config);
  ClosedLoopResult r = loop.run();
  std::printf("%s\n%s", name.c_str(), metricsToJson(r.metrics).c_str());
  return r;
}

// ---- What the robot did, from the simulator's truth (RunSample p_WB, v_WB, theta_WB, omega_W,
// contacts_true), never from the estimate the controllers ran on. ----

bool inContact(const RunSample& s, int leg) { return ((s.contacts_true >> leg) & 1u) != 0u; }

template <typename F>
double fractionOf(const std::vector<RunSample>& samples, double t0, double t1, F&& predicate) {
  long n = 0, hits = 0;
  for (const RunSample& s : samples) {
    if (s.t < t0 || s.t >= t1) continue;
    ++n;
    if (predicate(s)) ++hits;
  }
  return n == 0 ? std::nan("") : static_cast<double>(hits) / static_cast<double>(n);
}

// Lift-offs of @p leg in [t0, t1): contact -> no contact, the foot staying off for at least
// @p min_off s (a foot that bounces at touchdown for a few ms is not a step).
int liftOffs(const std::vector<RunSample>& samples, int leg, double t0, double t1,
             double min_off = 0.02) {
  int count = 0;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const RunSample& s = samples[i];
    if (s.t < t0 || s.t >= t1) continue;
    if (!(inContact(samples[i - 1], leg) && !inContact(s, leg))) continue;
    bool stays_off = true;
    for (std::size_t j = i; j < samples.size() && samples[j].t < s.t + min_off; ++j) {
      stays_off = stays_off && !inContact(samples[j], leg);
    }
    if (stays_off) ++count;
  }
  return count;
}

// The same figures of a gait template, exact over one cycle: the fraction of the cycle a leg is
// in contact (duty factor), the fraction two legs share their contact state, swing phases.
double templateDuty(const Gait& gait, int leg) {
  double in = 0.0;
  for (int k = 0; k < gait.numModes(); ++k) {
    if (gait.modes()[k].inContact(leg)) {
      in += gait.switching_times()[k + 1] - gait.switching_times()[k];
    }
  }
  return in / gait.duration();
}
double templateAgreement(const Gait& gait, int a, int b) {
  double same = 0.0;
  for (int k = 0; k < gait.numModes(); ++k) {
    if (gait.modes()[k].inContact(a) == gait.modes()[k].inContact(b)) {
      same += gait.switching_times()[k + 1] - gait.switching_times()[k];
    }
  }
  return same / gait.duration();
}
int templateSwings(const Gait& gait, int leg) {
  int n = 0;
  for (int k = 0; k < gait.numModes(); ++k) {
    const int prev = (k + gait.numModes() - 1) % gait.numModes();
    if (gait.modes()[prev].inContact(leg) && !gait.modes()[k].inContact(leg)) ++n;
  }
  return n;
}

const char* const kLegName[kNumLegs] = {"LF", "RF", "LH", "RH"};

// How far a measured contact transition may sit from the planned one (s). The swing ends at
// task.yaml's touchdown_velocity (-0.4 m/s) and starts at its liftoff_velocity (0.2 m/s): a
// foot that is 1 cm off its height profile (the WBC's swing tracking, the 2 cm foot sphere's
// contact with the floor, the base height error) meets or leaves the floor 25-50 ms off the
// plan, and the stance legs' compression shifts a touchdown by a few ms more. 60 ms covers it.
constexpr double kTransitionTimingError = 0.06;

// Asserts that the true foot contacts in [t0, t1) show @p gait: every leg's duty factor and
// every pair of legs' agreement as in the template, within the timing error of their
// transitions per cycle, and (for a leg that steps) one lift-off per planned swing phase.
void expectGaitPattern(const std::vector<RunSample>& samples, const Gait& gait, double t0,
                       double t1) {
  SCOPED_TRACE("gait " + gait.name() + " in [" + std::to_string(t0) + ", " +
               std::to_string(t1) + ") s");
  const double cycles = (t1 - t0) / gait.duration();
  for (int a = 0; a < kNumLegs; ++a) {
    const double duty = fractionOf(samples, t0, t1, [a](const RunSample& s) {
      return inContact(s, a);
    });
    // Two transitions per swing phase, each off by at most kTransitionTimingError.
    const double duty_tol = std::max(0.02, 2 * templateSwings(gait, a) * kTransitionTimingError /
                                               gait.duration());
    std::printf("  %-13s %s duty %.3f (template %.3f, tol %.3f), lift-offs %d (template %.1f)\n",
                gait.name().c_str(), kLegName[a], duty, templateDuty(gait, a), duty_tol,
                liftOffs(samples, a, t0, t1), templateSwings(gait, a) * cycles);
    EXPECT_NEAR(duty, templateDuty(gait, a), duty_tol) << kLegName[a];
    // Lift-offs: one per planned swing phase; the window cuts at most one cycle's worth at
    // its ends.
    const double expected = templateSwings(gait, a) * cycles;
    EXPECT_NEAR(liftOffs(samples, a, t0, t1), expected, templateSwings(gait, a) + 0.5)
        << kLegName[a];
    for (int b = a + 1; b < kNumLegs; ++b) {
      const double same = fractionOf(samples, t0, t1, [a, b](const RunSample& s) {
        return inContact(s, a) == inContact(s, b);
      });
      // Every transition of either leg may disagree for up to the timing error.
      const double tol =
          std::max(0.02, 2 * (templateSwings(gait, a) + templateSwings(gait, b)) *
                             kTransitionTimingError / gait.duration());
      std::printf("  %-13s %s-%s agree %.3f (template %.3f, tol %.3f)\n", gait.name().c_str(),
                  kLegName[a], kLegName[b], same, templateAgreement(gait, a, b), tol);
      EXPECT_NEAR(same, templateAgreement(gait, a, b), tol) << kLegName[a] << "-" << kLegName[b];
    }
  }
}

// Heading-frame base velocity (forward, lateral, yaw rate) of a sample, the frame of the command.
Eigen::Vector3d headingVelocity(const RunSample& s) {
  const double c = std::cos(s.theta_WB(0)), sn = std::sin(s.theta_WB(0));
  return Eigen::Vector3d(c * s.v_WB.x() + sn * s.v_WB.y(), -sn * s.v_WB.x() + c * s.v_WB.y(),
                         s.omega_W.z());
}

// Mean heading-frame velocity over [t0, t1).
Eigen::Vector3d meanHeadingVelocity(const std::vector<RunSample>& samples, double t0, double t1) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  long n = 0;
  for (const RunSample& s : samples) {
    if (s.t < t0 || s.t >= t1) continue;
    sum += headingVelocity(s);
    ++n;
  }
  return n == 0 ? Eigen::Vector3d::Constant(std::nan("")) : Eigen::Vector3d(sum / n);
}

// The sample at time t (the first at or after it).
const RunSample& sampleAt(const std::vector<RunSample>& samples, double t) {
  for (const RunSample& s : samples) {
    if (s.t >= t - 1e-9) return s;
  }
  return samples.back();
}

TEST(ClosedLoopTest, Stand) {
  const ClosedLoopConfig config = configOf("stand");
  const double nominal = config.legs.nominal_base_height;
  const RunMetrics m = run("stand");
  EXPECT_FALSE(m.fell) << m.fall_reason;
  EXPECT_NEAR(m.sim_time, 10.0, 1e-6);
  EXPECT_NEAR(m.base_height.min, nominal, 0.02);
  EXPECT_NEAR(m.base_height.max, nominal, 0.02);
  EXPECT_LT(m.max_horizontal_drift, 0.05);
}

// The first time at or after which @p gait (requested at @p t_request while @p previous ran)
// surely runs: gait_schedule.h switches at the first cycle boundary of the running gait at or
// after the request + mpc.yaml's gait_switch_lead_time, so at the latest one cycle after that.
double gaitSurelyRunning(const ClosedLoopConfig& c, const std::string& previous, double t_request) {
  return t_request + c.mpc.gait_switch_lead_time + c.gaits.at(previous).duration();
}

// Trotting in place shows the trot: the diagonal pairs LF+RH and RF+LH alternate (each pair in
// step, the pairs out of step), every foot steps once per 0.7 s cycle with duty factor 0.5.
// A robot that stands has duty 1 and no lift-offs.
TEST(ClosedLoopTest, TrotInPlace) {
  const ClosedLoopConfig config = configOf("trot_in_place");
  const ClosedLoopResult r = runResult(config, "trot_in_place");
  const RunMetrics& m = r.metrics;
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.sim_time, 20.0, 1e-6);
  EXPECT_LT(m.max_horizontal_drift, 0.3);
  const double t0 = gaitSurelyRunning(config, "stance", config.scenario.commands[1].t);
  expectGaitPattern(r.samples, config.gaits.at("trot"), t0, config.scenario.duration);
}

TEST(ClosedLoopTest, TrotForward) {
  const RunMetrics m = run("trot_forward");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.mean_velocity.x(), 0.5, 0.05);
  EXPECT_LT(std::abs(m.mean_velocity.y()), 0.1);
}

TEST(ClosedLoopTest, TrotFast) {
  const RunMetrics m = run("trot_fast");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_GE(m.mean_velocity.x(), 0.85);
}

TEST(ClosedLoopTest, TrotLateral) {
  const RunMetrics m = run("trot_lateral");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.mean_velocity.y(), 0.3, 0.15 * 0.3);
}

TEST(ClosedLoopTest, TrotTurn) {
  const RunMetrics m = run("trot_turn");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.mean_velocity.z(), 0.5, 0.15 * 0.5);
}

// Every gait of the tour shows its own contact pattern in its window (from when it surely runs
// to when the next one may start), and the robot, commanded to stay in place throughout, stays
// near where it started.
TEST(ClosedLoopTest, GaitTour) {
  const ClosedLoopConfig config = configOf("gait_tour");
  const ClosedLoopResult r = runResult(config, "gait_tour");
  const RunMetrics& m = r.metrics;
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.sim_time, 38.0, 1e-6);
  const std::vector<ScenarioCommand>& commands = config.scenario.commands;
  ASSERT_GE(commands.size(), 2u);
  int windows = 0;
  for (std::size_t k = 1; k < commands.size(); ++k) {
    const double t0 = gaitSurelyRunning(config, commands[k - 1].gait, commands[k].t);
    const double t1 = k + 1 < commands.size()
                          ? commands[k + 1].t + config.mpc.gait_switch_lead_time
                          : config.scenario.duration;
    ASSERT_GT(t1 - t0, 2.0) << commands[k].gait;
    expectGaitPattern(r.samples, config.gaits.at(commands[k].gait), t0, t1);
    ++windows;
  }
  EXPECT_EQ(windows, 8);
  // Drift: every command of the tour is zero velocity, so the commanded displacement is 0. The
  // MPC plans from the measured state (no position feedback), so the base wanders with its
  // velocity error: 0.02 m/s (4 % of a 0.5 m/s trot, within the 10 % the trot tracks) over
  // the 37 s of stepping is 0.74 m; each gait is asked to stay within it.
  double max_drift = 0.0;
  for (const RunSample& s : r.samples) {
    max_drift = std::max(max_drift, (s.p_WB - r.samples.front().p_WB).head<2>().norm());
  }
  EXPECT_LT(max_drift, 0.02 * (config.scenario.duration - commands[1].t));
}

// A 100 N, 0.2 s lateral push while trotting in place: the base's lateral velocity jumps by
// about impulse / mass, and the robot brings it back to the zero command and keeps trotting.
// The jump is measured against the same run without the push (the runs are bit-identical up to
// the push), which removes the trot's own lateral sway.
TEST(ClosedLoopTest, PushLateral) {
  const ClosedLoopConfig config = configOf("push_lateral");
  ASSERT_EQ(config.scenario.pushes.size(), 1u);
  const ScenarioPush push = config.scenario.pushes[0];
  ClosedLoopConfig unpushed = config;
  unpushed.scenario.pushes.clear();
  unpushed.scenario.duration = push.t + 3.0;
  const ClosedLoopResult r = runResult(config, "push_lateral");
  const ClosedLoopResult base = runResult(unpushed, "push_lateral without the push");
  const RunMetrics& m = r.metrics;
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.sim_time, 12.0, 1e-6);

  ClosedLoop probe(config);
  const double mass = probe.sim().totalMass(), base_mass = probe.sim().baseMass();
  const double t_end = push.t + push.duration;
  const Eigen::Vector3d dv =
      sampleAt(r.samples, t_end).v_WB - sampleAt(base.samples, t_end).v_WB;
  const double jump = push.force.y() * push.duration / mass;  // impulse / mass
  // The base moves faster than the centre of mass while the feet stay planted: each leg's hip
  // moves with the base and its foot stays, so on average the legs move at about half the
  // base's velocity, and the base's share of the momentum is that of m_base + m_legs / 2.
  const double jump_planted =
      push.force.y() * push.duration / (base_mass + 0.5 * (mass - base_mass));
  std::printf("push: mass %.2f kg (base %.2f kg), impulse/mass %.3f m/s, with the feet planted "
              "%.3f m/s; velocity jump (%.3f, %.3f, %.3f) m/s\n",
              mass, base_mass, jump, jump_planted, dv.x(), dv.y(), dv.z());
  // Below: during the 0.2 s the stance feet's friction also acts, and the MPC, which sees the
  // push only through the velocity error it causes (one update and the 10 ms latency later),
  // pushes back with the stance legs. Above half of impulse / mass: to cancel half of a 100 N
  // push within the 0.2 s the legs would have to push back with 50 N from the first instant.
  EXPECT_GT(dv.y(), 0.5 * jump);
  // Above: at most the planted-feet figure (the friction only takes momentum away).
  EXPECT_LT(dv.y(), jump_planted);

  // Recovery: within 1.5 s after the push (two trot cycles, metrics.h's settle_time) the
  // lateral velocity, averaged over one trot cycle (0.7 s, removing the gait's own sway), is
  // back within 0.05 m/s (13 % of the jump) of the zero command, and stays there.
  const double cycle = config.gaits.at("trot").duration();
  for (double t = t_end + 1.5; t + cycle <= config.scenario.duration; t += 0.1) {
    const Eigen::Vector3d v = meanHeadingVelocity(r.samples, t, t + cycle);
    ASSERT_LT(v.head<2>().norm(), 0.05) << "at t = " << t << " s: " << v.transpose();
  }
  // ... and it still trots after the push.
  expectGaitPattern(r.samples, config.gaits.at("trot"), t_end + 1.5, config.scenario.duration);
}

// Full-speed reversals of several command components at once (a closed-loop sweep found them:
// with the command as a step the trot fell 0.56 / 0.59 s after the reversal). The MPC tracks
// the command with mpc.yaml's command_acceleration, and the robot stays up.
// the command with mpc.yaml's command_acceleration, and the robot stays up. Before the reversal
// it tracks the first command; after the ramp (|change| / command_acceleration) it tracks the
// reversed one.
void expectReversalTracked(const std::string& scenario) {
  const ClosedLoopConfig config = configOf(scenario);
  const ClosedLoopResult r = runResult(config, scenario);
  const RunMetrics& m = r.metrics;
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.sim_time, 12.0, 1e-6);
  const std::vector<ScenarioCommand>& c = config.scenario.commands;
  ASSERT_EQ(c.size(), 4u);
  const Eigen::Vector3d first(c[2].vx, c[2].vy, c[2].wz), reversed(c[3].vx, c[3].vy, c[3].wz);
  ASSERT_LT(reversed.dot(first), 0.0);
  // The command the MPC tracks moves at command_acceleration (linear on (vx, vy), yaw on wz).
  const double ramp_up =
      std::max(first.head<2>().norm() / config.mpc.command_acceleration.linear,
               std::abs(first.z()) / config.mpc.command_acceleration.yaw);
  const double ramp_reverse =
      std::max((reversed - first).head<2>().norm() / config.mpc.command_acceleration.linear,
               std::abs(reversed.z() - first.z()) / config.mpc.command_acceleration.yaw);
  // The robot follows the ramp with a lag: the MPC's reference starts from the measured state
  // and a trot cycle (0.7 s) passes before both diagonals have stepped to the new velocity. So
  // each window starts one cycle + 0.5 s after the ramp ends and is averaged over whole
  // cycles' worth of samples.
  const double lag = config.gaits.at("trot").duration() + 0.5;
  const Eigen::Vector3d before = meanHeadingVelocity(r.samples, c[2].t + ramp_up + lag, c[3].t);
  const Eigen::Vector3d after =
      meanHeadingVelocity(r.samples, c[3].t + ramp_reverse + lag, config.scenario.duration);
  std::printf("%s: ramps %.2f / %.2f s; before (%.3f, %.3f, %.3f) for (%.2f, %.2f, %.2f); "
              "after (%.3f, %.3f, %.3f) for (%.2f, %.2f, %.2f)\n",
              scenario.c_str(), ramp_up, ramp_reverse, before.x(), before.y(), before.z(),
              first.x(), first.y(), first.z(), after.x(), after.y(), after.z(), reversed.x(),
              reversed.y(), reversed.z());
  // Tolerance: 15 % of the full-speed command, the bar of trot_fast at the same 1 m/s (the
  // limit of task.yaml's command range, where the legs' reach limits the step length), and
  // 0.1 m/s / 0.1 rad/s on components commanded zero (the trot's sway and heading error).
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(before(i), first(i), std::max(0.15 * std::abs(first(i)), 0.1))
        << "component " << i;
    EXPECT_NEAR(after(i), reversed(i), std::max(0.15 * std::abs(reversed(i)), 0.1))
        << "component " << i;
  }
}

TEST(ClosedLoopTest, TrotReverseTurn) { expectReversalTracked("trot_reverse_turn"); }

TEST(ClosedLoopTest, TrotReverseAll) { expectReversalTracked("trot_reverse_all"); }

// trot_forward with the simulator's seeded sensor noise (noisy encoders and IMU reach the MPC
// and the WBC): the same bars as trot_forward.
TEST(ClosedLoopTest, TrotForwardWithSensorNoise) {
  ASSERT_TRUE(configOf("trot_forward_noisy").sim.sensor_noise);
  const RunMetrics m = run("trot_forward_noisy");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.mean_velocity.x(), 0.5, 0.05);
  EXPECT_LT(std::abs(m.mean_velocity.y()), 0.1);
}

// The noise reaches the controllers (a noisy run leaves the clean trajectory) and is seeded:
// the same seed repeats the run bit for bit, another seed does not.
TEST(ClosedLoopTest, NoisyRunsAreSeededAndDifferFromTheCleanRun) {
  ClosedLoopConfig noisy = configOf("trot_forward_noisy");
  noisy.scenario.duration = 2.5;
  ClosedLoopConfig other_seed = noisy;
  other_seed.sim.noise_seed = noisy.sim.noise_seed + 1;
  ClosedLoopConfig clean = noisy;
  clean.sim.sensor_noise = false;
  ClosedLoop a(noisy), b(noisy), c(other_seed), d(clean);
  const ClosedLoopResult ra = a.run(), rb = b.run(), rc = c.run(), rd = d.run();
  ASSERT_EQ(ra.samples.size(), rb.samples.size());
  EXPECT_EQ(ra.samples.back().p_WB, rb.samples.back().p_WB);
  EXPECT_EQ(ra.samples.back().theta_WB, rb.samples.back().theta_WB);
  EXPECT_NE(ra.samples.back().p_WB, rc.samples.back().p_WB);
  EXPECT_NE(ra.samples.back().p_WB, rd.samples.back().p_WB);
  for (const ClosedLoopResult* r : {&ra, &rc, &rd}) EXPECT_FALSE(r->metrics.fell);
}

// A latency longer than the MPC period (25 ms at 100 Hz): the solves in flight arrive one
// after the other and the robot walks as with the default 10 ms (the latency model used to
// postpone the pending policy at every solve, so none arrived: safe mode, standing still).
TEST(ClosedLoopTest, TrotForwardWithALatencyLongerThanTheMpcPeriod) {
  ClosedLoopConfig config = configOf("trot_forward");
  config.mpc.latency_ms = 25.0;
  ClosedLoop loop(config);
  const RunMetrics m = loop.run().metrics;
  std::printf("%s", metricsToJson(m).c_str());
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_EQ(m.wbc_safe_mode_fraction, 0.0);
  EXPECT_NEAR(m.mean_velocity.x(), 0.5, 0.05);
  EXPECT_LT(std::abs(m.mean_velocity.y()), 0.1);
}

// A floor with friction 0.25 and a step to 1.0 m/s, the MPC's friction cone told the floor's
// friction (scenario key mpc.friction_coefficient).
TEST(ClosedLoopTest, TrotSlipperyWithTheFloorFrictionKnown) {
  const ClosedLoopConfig config = configOf("trot_slippery");
  EXPECT_EQ(config.task.friction_cone.friction_coefficient, 0.25);
  const RunMetrics m = run("trot_slippery");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.mean_velocity.x(), 1.0, 0.1);
  EXPECT_LT(std::abs(m.mean_velocity.y()), 0.1);
}

// 15 kg of payload the MPC does not know about: the external-force estimate carries it (the
// run fell at 4.0 s without); with the estimate off the same run still falls, so the scenario
// keeps testing the estimate.
TEST(ClosedLoopTest, TrotPayloadCarriedByTheExternalForceEstimate) {
  const ClosedLoopConfig config = configOf("trot_payload");
  const RunMetrics m = run("trot_payload");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.mean_velocity.x(), 0.5, 0.05);
  EXPECT_GE(m.base_height.min, config.legs.nominal_base_height - 0.05);
  ClosedLoopConfig off = config;
  off.mpc.external_force_estimate.gain = 0.0;
  ClosedLoop loop(off);
  EXPECT_TRUE(loop.run().metrics.fell);
}

TEST(ClosedLoopTest, FixedLatencyRunsAreBitIdentical) {
  ClosedLoopConfig config = configOf("trot_forward");
  config.scenario.duration = 2.5;
  ClosedLoop a(config), b(config);
  const ClosedLoopResult ra = a.run(), rb = b.run();
  ASSERT_EQ(ra.samples.size(), rb.samples.size());
  EXPECT_EQ(ra.samples.back().p_WB, rb.samples.back().p_WB);
  EXPECT_EQ(ra.samples.back().theta_WB, rb.samples.back().theta_WB);
}

// A WBC that applies feedback gains with an MPC that does not compute them is a configuration
// error, reported before anything runs; with the gains on both sides the loop runs.
TEST(ClosedLoopTest, FeedbackGainsMustBeComputedWhenTheWbcUsesThem) {
  ClosedLoopConfig config = configOf("trot_forward");
  config.scenario.duration = 0.5;
  config.wbc.use_feedback_gains = true;
  config.mpc.sqp.use_feedback_policy = false;
  try {
    ClosedLoop loop(config);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("use_feedback_gains"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("use_feedback_policy: true"), std::string::npos) << e.what();
  }
  config.mpc.sqp.use_feedback_policy = true;
  ClosedLoop loop(config);
  EXPECT_FALSE(loop.run().metrics.fell);
}

// A push far beyond anything physical makes MuJoCo reset its state to qpos0 at t = 0; the run
// must end there as a fall with that reason, on a clock that never jumps back (it used to go on
// from the reset state and report "no fall" after a shortened, non-monotonic run).
TEST(ClosedLoopTest, AnUnstableSimulationEndsTheRunAsAFall) {
  ClosedLoopConfig config = configOf("stand");
  config.scenario.duration = 1.5;
  ScenarioPush push;
  push.t = 0.5;
  push.duration = 0.01;
  push.force = Eigen::Vector3d(0.0, 1e13, 0.0);
  config.scenario.pushes = {push};
  ClosedLoop loop(config);
  const ClosedLoopResult result = loop.run();
  const RunMetrics& m = result.metrics;
  EXPECT_TRUE(m.fell);
  EXPECT_NE(m.fall_reason.find("unstable"), std::string::npos) << m.fall_reason;
  EXPECT_GE(m.fall_time, 0.5);
  EXPECT_LT(m.fall_time, 0.52);
  EXPECT_NEAR(m.sim_time, m.fall_time, 1e-9);
  for (std::size_t i = 1; i < result.samples.size(); ++i) {
    ASSERT_GT(result.samples[i].t, result.samples[i - 1].t) << "sample " << i;
  }
}

// Values valid on their own but not together are errors that name both files and keys: an
// MPC whose policies go stale before the next one arrives (latency + period above the WBC's
// max_policy_age) and an initial gait that gaits.yaml does not have.
TEST(ClosedLoopTest, SettingsThatDoNotFitTogetherAreErrors) {
  const ClosedLoopFiles files = ClosedLoopFiles::fromRoot(LEGGED_NMPC_SOURCE_DIR);
  const std::string dir = ::testing::TempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "w");
    EXPECT_NE(f, nullptr) << path;
    std::fputs(text.c_str(), f);
    std::fclose(f);
    return path;
  };
  auto error = [](const ClosedLoopFiles& fs, const std::string& scenario) {
    try {
      loadClosedLoopConfig(fs, scenario);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string slow =
      write("latency.yaml", "duration: 2\nmpc: {latency_ms: 260}\n");
  std::string msg = error(files, slow);
  EXPECT_NE(msg.find("latency_ms"), std::string::npos) << msg;
  EXPECT_NE(msg.find("wbc.yaml: key 'max_policy_age'"), std::string::npos) << msg;
  msg = error(files, write("rate.yaml", "duration: 2\nmpc: {rate_hz: 3}\n"));
  EXPECT_NE(msg.find("rate_hz"), std::string::npos) << msg;
  EXPECT_EQ(error(files, write("ok.yaml", "duration: 2\nmpc: {latency_ms: 200, rate_hz: 25}\n")),
            "no error");
  // With the latency measured (the solve time) only the period is known beforehand.
  const ClosedLoopConfig base = configOf("stand");
  MpcSettings measured = base.mpc;
  measured.latency_mode = LatencyMode::kMeasured;
  measured.latency_ms = 1000.0;
  EXPECT_NO_THROW(
      checkSettingsFitTogether(measured, base.wbc, base.gaits, "mpc.yaml", "wbc.yaml", "g.yaml"));
  measured.rate_hz = 3.0;
  try {
    checkSettingsFitTogether(measured, base.wbc, base.gaits, "mpc.yaml", "wbc.yaml", "g.yaml");
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mpc.yaml: keys 1 / 'rate_hz'"), std::string::npos)
        << e.what();
  }

  std::string mpc_text;
  {
    std::FILE* f = std::fopen(files.mpc_yaml.c_str(), "r");
    ASSERT_NE(f, nullptr);
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof(buffer), f)) > 0) mpc_text.append(buffer, n);
    std::fclose(f);
  }
  const std::size_t at = mpc_text.find("initial_gait: stance");
  ASSERT_NE(at, std::string::npos);
  mpc_text.replace(at, std::string("initial_gait: stance").size(), "initial_gait: stanc");
  ClosedLoopFiles typo = files;
  typo.mpc_yaml = write("mpc.yaml", mpc_text);
  msg = error(typo, write("plain.yaml", "duration: 2\n"));
  EXPECT_NE(msg.find(typo.mpc_yaml), std::string::npos) << msg;
  EXPECT_NE(msg.find("key 'initial_gait': unknown gait 'stanc'"), std::string::npos) << msg;
}

}  // namespace
}  // namespace legged_nmpc
