/// Closed-loop speed: the trot_forward scenario in lockstep (MuJoCo 1 kHz + MPC at 100 Hz with
/// one real-time SQP iteration on one thread + WBC), reported as wall time per run and as the
/// real-time factor (simulated seconds per wall second) in the counter `real_time_factor`.
/// Goal of issue 5: >= 3x real time on this machine.

#include <string>

#include "bench_common.h"
#include "legged_nmpc/runner/closed_loop.h"

namespace {

using namespace legged_nmpc;

void BM_ClosedLoopTrotForward(benchmark::State& state) {
  const std::string root = LEGGED_NMPC_SOURCE_DIR;
  static const ClosedLoopConfig config = [&] {
    ClosedLoopConfig c = loadClosedLoopConfig(ClosedLoopFiles::fromRoot(root),
                                              root + "/config/scenarios/trot_forward.yaml");
    c.mpc.num_threads = 1;
    return c;
  }();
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
    ->Iterations(1)
    ->Repetitions(3)
    ->ComputeStatistics("p99", legged_nmpc::bench::p99)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

}  // namespace
