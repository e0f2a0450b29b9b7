/// Tests of run_log.h, the log.csv reader behind legged_nmpc_record: columns by name, the
/// interpolation between rows (shortest arc for the angles), every rejected input, and a
/// round trip through the real closed loop so that a change of the runner's log format
/// breaks this test rather than the videos.

#include "../src/apps/run_log.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "legged_nmpc/runner/closed_loop.h"

namespace legged_nmpc {
namespace {

std::string tempPath(const std::string& name) {
  const std::string dir = std::string(LEGGED_NMPC_BINARY_DIR) + "/run_log_test";
  ::mkdir(dir.c_str(), 0755);
  return dir + "/" + name;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = tempPath(name);
  std::ofstream(path) << text;
  return path;
}

// The columns the reader needs, in a different order than the runner writes them, with
// columns it does not know in between: the reader must go by name.
std::string header() {
  std::string h = "extra_before";
  for (int j = 11; j >= 0; --j) h += ",q_" + runLogJointName(static_cast<std::size_t>(j));
  return h + ",roll,pitch,yaw,pz,py,px,t,gait,vy_heading,vx_heading,cmd_wz,cmd_vy,cmd_vx,"
             "extra_after";
}

// A row of header(): joint j = q0 + 0.01 j, other values as given.
std::string row(double t, const std::string& gait, double px, double yaw, double q0,
                double vx_cmd = 0.5) {
  std::string r = "7";
  for (int j = 11; j >= 0; --j) r += "," + std::to_string(q0 + 0.01 * j);
  char rest[256];
  std::snprintf(rest, sizeof(rest), ",0.03,0.02,%.9f,0.55,0.25,%.9f,%.9f,%s,0.1,0.4,0.2,0,%g,x",
                yaw, px, t, gait.c_str(), vx_cmd);
  return r + rest + "\n";
}

TEST(RunLogTest, ReadsColumnsByName) {
  const std::string path = writeFile(
      "by_name.csv", header() + "\n" + row(0.0, "stance", 1.5, 0.3, -0.2) +
                         row(0.01, "trot", 1.6, 0.4, -0.1));
  const std::vector<RunLogPose> poses = readRunLog(path);
  ASSERT_EQ(poses.size(), 2u);
  const RunLogPose& p = poses[0];
  EXPECT_EQ(p.t, 0.0);
  EXPECT_EQ(p.gait, "stance");
  EXPECT_DOUBLE_EQ(p.p_WB.x(), 1.5);
  EXPECT_DOUBLE_EQ(p.p_WB.y(), 0.25);
  EXPECT_DOUBLE_EQ(p.p_WB.z(), 0.55);
  EXPECT_DOUBLE_EQ(p.theta_WB(0), 0.3);   // yaw
  EXPECT_DOUBLE_EQ(p.theta_WB(1), 0.02);  // pitch
  EXPECT_DOUBLE_EQ(p.theta_WB(2), 0.03);  // roll
  for (int j = 0; j < 12; ++j) EXPECT_NEAR(p.q_joints(j), -0.2 + 0.01 * j, 1e-12) << j;
  EXPECT_DOUBLE_EQ(p.command.x(), 0.5);
  EXPECT_DOUBLE_EQ(p.command.y(), 0.0);
  EXPECT_DOUBLE_EQ(p.command.z(), 0.2);
  EXPECT_DOUBLE_EQ(p.v_heading.x(), 0.4);
  EXPECT_DOUBLE_EQ(p.v_heading.y(), 0.1);
  EXPECT_EQ(poses[1].gait, "trot");
}

TEST(RunLogTest, InterpolatesBetweenRowsAndClampsOutside) {
  const std::vector<RunLogPose> poses = readRunLog(writeFile(
      "interp.csv", header() + "\n" + row(1.0, "stance", 0.0, 0.0, 0.0, 0.0) +
                        row(1.1, "trot", 1.0, 0.2, 0.5, 0.5) + row(1.3, "trot", 3.0, 0.2, 0.5)));
  const RunLogPose quarter = runLogPoseAt(poses, 1.025);
  EXPECT_DOUBLE_EQ(quarter.t, 1.025);
  EXPECT_NEAR(quarter.p_WB.x(), 0.25, 1e-12);
  EXPECT_NEAR(quarter.theta_WB(0), 0.05, 1e-12);
  for (int j = 0; j < 12; ++j) EXPECT_NEAR(quarter.q_joints(j), 0.125 + 0.01 * j, 1e-12) << j;
  EXPECT_EQ(quarter.gait, "stance");  // the nearer row's
  EXPECT_EQ(quarter.command.x(), 0.0);
  const RunLogPose later = runLogPoseAt(poses, 1.2);  // second interval
  EXPECT_NEAR(later.p_WB.x(), 2.0, 1e-12);
  EXPECT_EQ(later.gait, "trot");
  EXPECT_EQ(runLogPoseAt(poses, 0.0).p_WB.x(), 0.0);   // before the log: the first row
  EXPECT_EQ(runLogPoseAt(poses, 9.0).p_WB.x(), 3.0);   // after it: the last row
  EXPECT_NEAR(runLogPoseAt(poses, 1.1).p_WB.x(), 1.0, 1e-12);  // on a row: that row
}

TEST(RunLogTest, AnglesTakeTheShortestArc) {
  // yaw logged across +-pi: half way is pi (or -pi), not 0 (a full turn the wrong way).
  const std::vector<RunLogPose> poses =
      readRunLog(writeFile("wrap.csv", header() + "\n" + row(0.0, "trot", 0.0, M_PI - 0.1, 0.0) +
                                           row(0.01, "trot", 0.0, -M_PI + 0.1, 0.0)));
  const double yaw_mid = runLogPoseAt(poses, 0.005).theta_WB(0);
  EXPECT_NEAR(std::remainder(yaw_mid - M_PI, 2.0 * M_PI), 0.0, 1e-9) << yaw_mid;
  const double yaw_quarter = runLogPoseAt(poses, 0.0025).theta_WB(0);
  EXPECT_NEAR(std::remainder(yaw_quarter - (M_PI - 0.05), 2.0 * M_PI), 0.0, 1e-9);
}

void expectRejected(const std::string& name, const std::string& text,
                    const std::string& message_part) {
  const std::string path = writeFile(name, text);
  try {
    readRunLog(path);
    ADD_FAILURE() << name << ": accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(message_part), std::string::npos) << what;
  }
}

TEST(RunLogTest, RejectsBadLogsNamingFileLineAndColumn) {
  const std::string good = row(0.0, "trot", 0.0, 0.0, 0.0);
  const std::string next = row(0.01, "trot", 0.0, 0.0, 0.0);
  std::string no_pz = header();
  no_pz.replace(no_pz.find(",pz,"), 4, ",pZ,");
  expectRejected("no_column.csv", no_pz + "\n" + good + next, "no column 'pz'");
  expectRejected("short_row.csv", header() + "\n" + good + "0.01,trot\n", ":3: 2 cells");
  std::string nan_row = next;
  nan_row.replace(nan_row.find(",0.55,"), 6, ",nan,");
  expectRejected("nan.csv", header() + "\n" + good + nan_row, ":3: column 'pz' is 'nan'");
  std::string text_row = next;
  text_row.replace(text_row.find(",0.55,"), 6, ",0.5m,");
  expectRejected("text.csv", header() + "\n" + good + text_row, "column 'pz' is '0.5m'");
  expectRejected("not_increasing.csv", header() + "\n" + good + good, ":3: t = ");
  expectRejected("one_row.csv", header() + "\n" + good, "fewer than two rows");
  expectRejected("empty.csv", "", "empty file");
  EXPECT_THROW(readRunLog(tempPath("does_not_exist.csv")), std::invalid_argument);
  EXPECT_THROW(runLogPoseAt({}, 0.0), std::invalid_argument);
}

// The runner's own log.csv replays: same poses as the run's samples, at the log's rate.
TEST(RunLogTest, ReadsTheClosedLoopsLog) {
  const std::string scenario = writeFile("stand_short.yaml",
                                         "duration: 0.2\n"
                                         "commands:\n"
                                         "  - {t: 0.0, gait: stance}\n");
  const std::string out = tempPath("stand_short");
  ::mkdir(out.c_str(), 0755);
  const ClosedLoopConfig config =
      loadClosedLoopConfig(ClosedLoopFiles::fromRoot(LEGGED_NMPC_SOURCE_DIR), scenario);
  ClosedLoop loop(config);
  const ClosedLoopResult result = loop.run(out);
  ASSERT_FALSE(result.metrics.fell);
  const std::vector<RunLogPose> poses = readRunLog(out + "/log.csv");
  const std::size_t every = static_cast<std::size_t>(config.log_every_steps);
  ASSERT_EQ(poses.size(), (result.samples.size() + every - 1) / every);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const RunSample& s = result.samples[k * every];
    EXPECT_NEAR(poses[k].t, s.t, 1e-4) << k;
    EXPECT_LT((poses[k].p_WB - s.p_WB).cwiseAbs().maxCoeff(), 1e-5) << k;
    EXPECT_LT((poses[k].theta_WB - s.theta_WB).cwiseAbs().maxCoeff(), 1e-5) << k;
    EXPECT_EQ(poses[k].gait, "stance");
    // Standing still: the joints stay near the default stance.
    EXPECT_LT((poses[k].q_joints - config.legs.default_joint_positions).cwiseAbs().maxCoeff(),
              0.05)
        << k;
  }
}

}  // namespace
}  // namespace legged_nmpc
