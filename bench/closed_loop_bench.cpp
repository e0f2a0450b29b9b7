/// Closed-loop speed: the trot_forward scenario in lockstep (MuJoCo 1 kHz + MPC at 100 Hz with
/// one real-time SQP iteration on one thread + WBC), reported as wall time per run and as the
/// real-time factor (simulated seconds per wall second) in the counter `real_time_factor`.
/// Goal of issue 5: >= 3x real time on this machine. The argument chooses what the controllers
/// run on: 0 = the shipped default (the invariant EKF on the robot's sensors), 1 = the linear
/// KF, 2 = the simulator's ground truth (the cost of the estimator is the difference).

#include <string>

#include "bench_common.h"
#include "legged_nmpc/runner/closed_loop.h"

namespace {

using namespace legged_nmpc;

void BM_ClosedLoopTrotForward(benchmark::State& state) {
  const std::string root = LEGGED_NMPC_SOURCE_DIR;
  ClosedLoopConfig config = loadClosedLoopConfig(ClosedLoopFiles::fromRoot(root),
                                                 root + "/config/scenarios/trot_forward.yaml");
  config.mpc.sqp.num_threads = 1;
  if (state.range(0) == 1) config.estimator.kind = EstimatorKind::kLinearKf;
  if (state.range(0) == 2) config.estimator.kind = EstimatorKind::kGroundTruth;
  state.SetLabel(to_string(config.estimator.kind));
  double rtf = 0.0;
  bool fell = false;
  for (auto _ : state) {
    ClosedLoop loop(config);
    const ClosedLoopResult result = loop.run();
    rtf = result.metrics.real_time_factor;
    fell = fell || result.metrics.fell;
  }
  state.counters["real_time_factor"] = rtf;
  state.counters["fell"] = fell ? 1.0 : 0.0;
}
BENCHMARK(BM_ClosedLoopTrotForward)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Repetitions(3)
    ->ComputeStatistics("p99", legged_nmpc::bench::p99)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

}  // namespace
