/// @file qp_bench.cpp
/// Structured QP on the trot-shaped problem (N = 67, nx = nu = 24, 14 equality rows per stage
/// with the trot's equality pattern, random_lq_problem.h): projection, Riccati recursion, the
/// whole solve, and the SuiteSparse KKT reference; plus the projection of the same sizes with a
/// dense random D (no structure to exploit) for comparison.

#include <benchmark/benchmark.h>

#include "bench_common.h"
#include "legged_nmpc/testing/random_lq_problem.h"
#include "legged_nmpc/solver/riccati_solver.h"
#include "legged_nmpc/testing/sparse_kkt_solver.h"

namespace legged_nmpc {
namespace {

struct QpFixture {
  LqProblem problem = makeTrotShapedLqProblem();
  RiccatiSolver solver{problem.dimensions()};
  LqSolution solution{problem.dimensions()};
};

QpFixture& fixture() {
  static QpFixture fx;
  return fx;
}

// Equality projection of all 67 stages (QR of D^T, rotation, projected stage data).
void BM_ProjectionTrot(benchmark::State& state) {
  QpFixture& fx = fixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(fx.solver.projectConstraints(fx.problem));
    benchmark::ClobberMemory();
  }
}
LEGGED_NMPC_BENCHMARK(BM_ProjectionTrot);

// The same projection when D is dense (14 x 24 random): the worst case.
void BM_ProjectionDenseTrot(benchmark::State& state) {
  static LqProblem problem = makeDenseTrotShapedLqProblem();
  static RiccatiSolver solver(problem.dimensions());
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.projectConstraints(problem));
    benchmark::ClobberMemory();
  }
}
LEGGED_NMPC_BENCHMARK(BM_ProjectionDenseTrot);

// Backward + forward Riccati pass on the already projected problem (projected input size 10).
void BM_RiccatiTrot(benchmark::State& state) {
  QpFixture& fx = fixture();
  fx.solver.projectConstraints(fx.problem);
  for (auto _ : state) {
    benchmark::DoNotOptimize(fx.solver.riccatiRecursion(fx.problem, &fx.solution));
    benchmark::ClobberMemory();
  }
}
LEGGED_NMPC_BENCHMARK(BM_RiccatiTrot);

// The whole solve: projection + Riccati + back-substitution (inputs, gains, multipliers).
void BM_ProjectionRiccatiTrot(benchmark::State& state) {
  QpFixture& fx = fixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(fx.solver.solve(fx.problem, &fx.solution));
    benchmark::ClobberMemory();
  }
}
LEGGED_NMPC_BENCHMARK(BM_ProjectionRiccatiTrot);

// SuiteSparse reference: assemble the unprojected KKT system, UMFPACK factorize and solve.
void BM_SparseKktTrot(benchmark::State& state) {
  QpFixture& fx = fixture();
  static SparseKktSolver reference(fx.problem.dimensions());
  for (auto _ : state) {
    benchmark::DoNotOptimize(reference.solve(fx.problem, &fx.solution));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SparseKktTrot)->Apply([](benchmark::internal::Benchmark* b) {
  legged_nmpc::bench::configure(b, 100);  // ~10 ms per call: 100 single calls suffice
});

}  // namespace
}  // namespace legged_nmpc
