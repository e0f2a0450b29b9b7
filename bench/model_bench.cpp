// Rigid-body model timings on ANYmal C at a fixed random state (single calls, see bench_common.h).
#include <Eigen/Core>
#include <random>
#include <unsupported/Eigen/AutoDiff>  // needs Eigen/Core first

#include "bench_common.h"
#include "legged_nmpc/model/model.h"

namespace {

using legged_nmpc::RobotData;
using legged_nmpc::RobotModel;

struct ModelFixture {
  RobotModel model;
  RobotData data;
  Eigen::VectorXd q, v, a;

  ModelFixture()
      : model(legged_nmpc::loadRobotModel(
            std::string(LEGGED_NMPC_SOURCE_DIR) + "/urdf/anymal_c.urdf",
            legged_nmpc::loadLegFrames(std::string(LEGGED_NMPC_SOURCE_DIR) +
                                       "/config/anymal_c/robot.yaml"))),
        data(model) {
    std::mt19937 rng(1);
    std::normal_distribution<double> n(0.0, 0.3);
    q = Eigen::VectorXd::Zero(model.nq());
    v = Eigen::VectorXd::Zero(model.nv());
    a = Eigen::VectorXd::Zero(model.nv());
    for (int i = 0; i < model.nq(); ++i) q(i) = n(rng);
    for (int i = 0; i < model.nv(); ++i) v(i) = n(rng), a(i) = n(rng);
  }
};

ModelFixture& fixture() {
  static ModelFixture f;
  return f;
}

void BM_ForwardKinematics(benchmark::State& state) {
  ModelFixture& f = fixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(legged_nmpc::forwardKinematics(f.model, f.data, f.q));
  }
}
LEGGED_NMPC_BENCHMARK(BM_ForwardKinematics);

// FK + the 4 foot Jacobians (6 x 18 each) and the 3x3 leg blocks.
void BM_FootJacobians(benchmark::State& state) {
  ModelFixture& f = fixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(legged_nmpc::footJacobians(f.model, f.data, f.q));
  }
}
LEGGED_NMPC_BENCHMARK(BM_FootJacobians);

void BM_Rnea(benchmark::State& state) {
  ModelFixture& f = fixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(legged_nmpc::rnea(f.model, f.data, f.q, f.v, f.a));
  }
}
LEGGED_NMPC_BENCHMARK(BM_Rnea);

void BM_Crba(benchmark::State& state) {
  ModelFixture& f = fixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(legged_nmpc::crba(f.model, f.data, f.q));
  }
}
LEGGED_NMPC_BENCHMARK(BM_Crba);

// Centroidal momentum matrix (includes FK, composite inertias, CoM and I_com).
void BM_Cmm(benchmark::State& state) {
  ModelFixture& f = fixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(legged_nmpc::centroidalMomentumMatrix(f.model, f.data, f.q));
  }
}
LEGGED_NMPC_BENCHMARK(BM_Cmm);

// The same four in batches: their single-call times are near the timer resolution.
void BM_RneaBatch(benchmark::State& state) { BM_Rnea(state); }
LEGGED_NMPC_BENCHMARK_BATCH(BM_RneaBatch, 100);
void BM_CrbaBatch(benchmark::State& state) { BM_Crba(state); }
LEGGED_NMPC_BENCHMARK_BATCH(BM_CrbaBatch, 100);
void BM_CmmBatch(benchmark::State& state) { BM_Cmm(state); }
LEGGED_NMPC_BENCHMARK_BATCH(BM_CmmBatch, 100);
void BM_FootJacobiansBatch(benchmark::State& state) { BM_FootJacobians(state); }
LEGGED_NMPC_BENCHMARK_BATCH(BM_FootJacobiansBatch, 100);

// The AD path the centroidal dynamics may use: CMM (+ CoM) with d/dq of every entry
// (AutoDiffScalar with 18 fixed-size directions).
void BM_CmmAutoDiff(benchmark::State& state) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 18, 1>>;
  ModelFixture& f = fixture();
  static legged_nmpc::RobotDataTpl<AD> data(f.model);
  Eigen::Matrix<AD, 18, 1> q;
  for (int i = 0; i < 18; ++i) q(i) = AD(f.q(i), Eigen::Matrix<double, 18, 1>::Unit(i));
  for (auto _ : state) {
    benchmark::DoNotOptimize(legged_nmpc::centroidalMomentumMatrix(f.model, data, q));
  }
}
LEGGED_NMPC_BENCHMARK(BM_CmmAutoDiff);

}  // namespace
