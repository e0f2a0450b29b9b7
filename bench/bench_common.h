#pragma once
/// @file bench_common.h
/// Shared conventions for the Google Benchmark suite (scripts/bench.sh runs the binary).
///
/// Every benchmark reports per-call statistics: a registered benchmark runs its body once per
/// repetition (Iterations(1)) for many repetitions, and the aggregates are the median, the mean
/// and the 99th percentile over those single calls. Expensive set-up therefore goes into a
/// function-local static (built once), never into the timed body.
///
///   static void BM_Rnea(benchmark::State& state) {
///     static const Fixture& fx = fixture();      // built once
///     for (auto _ : state) benchmark::DoNotOptimize(rnea(...));
///   }
///   LEGGED_NMPC_BENCHMARK(BM_Rnea);
///
/// For sub-microsecond calls the timer resolution matters: use LEGGED_NMPC_BENCHMARK_BATCH,
/// which times batches of `batch` calls and reports the per-call time of each batch.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace legged_nmpc::bench {

inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = static_cast<std::size_t>(std::ceil(pos));
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

inline double p99(const std::vector<double>& v) { return percentile(v, 0.99); }

/// Per-call statistics over @p repetitions single calls (median, mean, p99, stddev).
inline benchmark::internal::Benchmark* configure(benchmark::internal::Benchmark* b,
                                                 int repetitions = 1000) {
  return b->Iterations(1)
      ->Repetitions(repetitions)
      ->ComputeStatistics("p99", p99)
      ->ReportAggregatesOnly(true)
      ->Unit(benchmark::kMicrosecond);
}

/// Statistics over @p repetitions batches of @p batch calls each (for sub-microsecond calls).
inline benchmark::internal::Benchmark* configureBatch(benchmark::internal::Benchmark* b,
                                                      int batch, int repetitions = 200) {
  return b->Iterations(batch)
      ->Repetitions(repetitions)
      ->ComputeStatistics("p99", p99)
      ->ReportAggregatesOnly(true)
      ->Unit(benchmark::kMicrosecond);
}

}  // namespace legged_nmpc::bench

#define LEGGED_NMPC_BENCHMARK(fn) \
  BENCHMARK(fn)->Apply([](benchmark::internal::Benchmark* b) { legged_nmpc::bench::configure(b); })
#define LEGGED_NMPC_BENCHMARK_BATCH(fn, batch)                         \
  BENCHMARK(fn)->Apply([](benchmark::internal::Benchmark* b) {          \
    legged_nmpc::bench::configureBatch(b, batch);                       \
  })
