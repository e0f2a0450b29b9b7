/// legged_nmpc_run — runs one closed-loop scenario (MuJoCo + MPC + WBC in lockstep) and writes
/// DIR/log.csv and DIR/metrics.json (runner/closed_loop.h, config/scenarios/*.yaml).
///
///   legged_nmpc_run --scenario FILE.yaml --out DIR [--root DIR]
///
/// The robot, task, gait, controller and scene files come from the installed share directory
/// (or the source tree, or --root). Exit codes: 0 run completed without a fall, 1 the robot
/// fell (metrics still written), 2 bad arguments or configuration (nothing was run).

#include <sys/stat.h>

#include <cstdio>
#include <exception>
#include <string>

#include "legged_nmpc/runner/closed_loop.h"

namespace {

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string defaultRoot() {
  const std::string installed = LEGGED_NMPC_SHARE_DIR;
  if (exists(installed + "/config/anymal_c/mpc.yaml")) return installed;
  return LEGGED_NMPC_SOURCE_DIR;
}

void usage() {
  std::printf("usage: legged_nmpc_run --scenario FILE.yaml --out DIR [--root DIR]\n");
}

bool makeDirectories(const std::string& path) {
  std::string partial;
  for (std::size_t i = 0; i <= path.size(); ++i) {
    if (i == path.size() || path[i] == '/') {
      if (!partial.empty() && !exists(partial) && ::mkdir(partial.c_str(), 0755) != 0) {
        return false;
      }
    }
    if (i < path.size()) partial += path[i];
  }
  return exists(path);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace legged_nmpc;
  std::string scenario, out, root;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      usage();
      return 0;
    } else if (arg == "--scenario" && i + 1 < argc) {
      scenario = argv[++i];
    } else if (arg == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (arg == "--root" && i + 1 < argc) {
      root = argv[++i];
    } else {
      std::fprintf(stderr, "error: unexpected argument '%s'\n", arg.c_str());
      usage();
      return 2;
    }
  }
  if (scenario.empty() || out.empty()) {
    std::fprintf(stderr, "error: --scenario and --out are required\n");
    usage();
    return 2;
  }
  if (root.empty()) root = defaultRoot();

  ClosedLoopConfig config;
  try {
    config = loadClosedLoopConfig(ClosedLoopFiles::fromRoot(root), scenario);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  if (!makeDirectories(out)) {
    std::fprintf(stderr, "error: cannot create the output directory '%s'\n", out.c_str());
    return 2;
  }
  try {
    ClosedLoop loop(config);
    const ClosedLoopResult result = loop.run(out);
    const RunMetrics& m = result.metrics;
    std::printf("scenario %s: %s after %.2f s simulated in %.2f s (%.1fx real time)\n",
                config.scenario.name.c_str(), m.fell ? "FELL" : "no fall", m.sim_time,
                m.wall_time, m.real_time_factor);
    if (m.fell) std::printf("  fall at %.3f s: %s\n", m.fall_time, m.fall_reason.c_str());
    std::printf("  mean velocity [vx vy wz] = [%.3f %.3f %.3f], rmse = [%.3f %.3f %.3f]\n",
                m.mean_velocity.x(), m.mean_velocity.y(), m.mean_velocity.z(),
                m.velocity_tracking_rmse.x(), m.velocity_tracking_rmse.y(),
                m.velocity_tracking_rmse.z());
    std::printf("  base height min/mean/max = %.3f / %.3f / %.3f m, max |roll| %.3f, "
                "max |pitch| %.3f rad, drift %.3f m\n",
                m.base_height.min, m.base_height.mean, m.base_height.max, m.max_abs_roll,
                m.max_abs_pitch, m.max_horizontal_drift);
    std::printf("  MPC solve p50/p99/max = %.2f / %.2f / %.2f ms, %d SQP failures of %d\n",
                m.solve_p50, m.solve_p99, m.solve_max, m.sqp_failures, m.mpc_updates);
    if (m.wbc_safe_mode_fraction > 0.0) {
      std::printf("  WARNING: the WBC was in its safe mode (no usable policy) %.1f %% of the run\n",
                  100.0 * m.wbc_safe_mode_fraction);
    }
    std::printf("  wrote %s/metrics.json and %s/log.csv\n", out.c_str(), out.c_str());
    return m.fell ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
