/// @file sqp_bench.cpp
/// One SQP iteration of the trot problem (the real-time-iteration case): ANYmal C, trot at
/// 0.5 m/s forward from standing, N = 67 intervals with RK4, the standing-gait guess,
/// max_iterations = 1. Single-rigid-body (Srbd) and full centroidal (Full) dynamics, 1 and 2
/// threads (the benchmark argument). Besides the per-call time, the per-phase times of
/// SqpIterationStats are reported as counters (ms): fact = wall time of the pipelined LQ
/// approximation + projection + backward pass, within it lq and proj (time summed over threads)
/// and backward (one thread); riccati = forward pass + back-substitution (wall); ls = line
/// search (wall), plus the line-search trials.

#include <benchmark/benchmark.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.h"
#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/model.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/ocp/gait/gait.h"
#include "legged_nmpc/ocp/gait/gait_schedule.h"
#include "legged_nmpc/ocp/locomotion_problem.h"
#include "legged_nmpc/ocp/task_settings.h"
#include "legged_nmpc/solver/sqp_solver.h"

namespace legged_nmpc {
namespace {

std::string sourcePath(const std::string& relative) {
  return std::string(LEGGED_NMPC_SOURCE_DIR) + "/" + relative;
}

// The trot problem of one centroidal model kind, set up once, with one solver per thread count.
struct TrotFixture {
  explicit TrotFixture(CentroidalModelKind kind)
      : legs(loadLegFrames(sourcePath("config/anymal_c/robot.yaml"))),
        model(loadRobotModel(legs.urdf_path, legs)),
        task(withKind(loadTaskSettings(sourcePath("config/anymal_c/task.yaml")), kind)),
        problem(model, legs, task) {
    const GaitSchedule gaits(loadGaitLibrary(sourcePath("config/anymal_c/gaits.yaml")), "trot",
                             0.0);
    const StateVector standing = problem.standingState();
    problem.setup(0.0, standing, gaits.modeSchedule(0.0, task.horizon),
                  VelocityCommand{0.5, 0.0, 0.0});
    problem.standingGaitGuess(standing, &x_guess, &u_guess);
    x0 = standing;
  }

  static TaskSettings withKind(TaskSettings t, CentroidalModelKind kind) {
    t.centroidal_model = kind;
    return t;
  }

  SqpSolver& solver(int threads) {
    auto& s = solvers[static_cast<std::size_t>(threads)];
    if (!s) {
      SqpSettings settings;
      settings.max_iterations = 1;
      settings.num_threads = threads;
      s = std::make_unique<SqpSolver>(problem, settings);
      s->solve(x0, x_guess, u_guess);  // warm caches
    }
    return *s;
  }

  LegFrames legs;
  RobotModel model;
  TaskSettings task;
  LocomotionProblem problem;
  Eigen::VectorXd x0;
  std::vector<Eigen::VectorXd> x_guess, u_guess;
  std::array<std::unique_ptr<SqpSolver>, 3> solvers;
};

TrotFixture& fixture(CentroidalModelKind kind) {
  static TrotFixture srbd(CentroidalModelKind::kSingleRigidBody);
  static TrotFixture full(CentroidalModelKind::kFullCentroidal);
  return kind == CentroidalModelKind::kSingleRigidBody ? srbd : full;
}

void runSqpIteration(benchmark::State& state, CentroidalModelKind kind) {
  TrotFixture& fx = fixture(kind);
  SqpSolver& sqp = fx.solver(static_cast<int>(state.range(0)));
  const SqpResult* result = nullptr;
  for (auto _ : state) {
    result = &sqp.solve(fx.x0, fx.x_guess, fx.u_guess);
    benchmark::ClobberMemory();
  }
  if (result == nullptr || result->statistics.empty() || !isUsable(result->status)) {
    state.SkipWithError("the SQP iteration failed");
    return;
  }
  const SqpIterationStats& it = result->statistics.front();
  state.counters["fact_ms"] = it.factorization_ms;  // wall: LQ + projection + backward
  state.counters["lq_ms"] = it.lq_approximation_ms;    // summed over threads
  state.counters["proj_ms"] = it.projection_ms;
  state.counters["riccati_ms"] = it.riccati_ms;
  state.counters["backward_ms"] = it.backward_ms;
  state.counters["ls_ms"] = it.line_search_ms;
  state.counters["ls_trials"] = it.line_search_trials;
}

void BM_SqpIterationTrotSrbd(benchmark::State& state) {
  runSqpIteration(state, CentroidalModelKind::kSingleRigidBody);
}
void BM_SqpIterationTrotFull(benchmark::State& state) {
  runSqpIteration(state, CentroidalModelKind::kFullCentroidal);
}
LEGGED_NMPC_BENCHMARK(BM_SqpIterationTrotSrbd)->Arg(1)->Arg(2);
LEGGED_NMPC_BENCHMARK(BM_SqpIterationTrotFull)->Arg(1)->Arg(2);

}  // namespace
}  // namespace legged_nmpc
