/// @file centroidal_bench.cpp
/// Cost of the centroidal dynamics per shooting-node evaluation (one SQP iteration needs about
/// 270 f + Jacobians: 67 intervals × 4 RK4 stages + the nodes). Each repetition evaluates a
/// different one of 64 random (s, u) pairs, so CentroidalDynamics' last-point cache never hits.

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "bench_common.h"
#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/ocp/dynamics/centroidal_dynamics.h"
#include "legged_nmpc/testing/centroidal_dynamics_reference.h"
#include "legged_nmpc/ocp/locomotion_problem.h"

namespace legged_nmpc {
namespace {

struct CentroidalFixture {
  LegFrames legs =
      loadLegFrames(std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/robot.yaml");
  RobotModel model = loadRobotModel(legs);
  std::vector<StateVector> states;
  std::vector<InputVector> inputs;

  CentroidalFixture() {
    std::mt19937 rng(2024);
    std::normal_distribution<double> n(0.0, 1.0);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    for (int i = 0; i < 64; ++i) {
      StateVector s;
      s << 0.5 * n(rng), 0.5 * n(rng), 0.5 * n(rng), 0.05 * n(rng), 0.05 * n(rng),
          0.05 * n(rng), uni(rng), uni(rng), 0.5, M_PI * uni(rng), 0.3 * uni(rng),
          0.3 * uni(rng), Eigen::Matrix<double, kNumJoints, 1>::Zero();
      s.tail<kNumJoints>() = legs.default_joint_positions;
      for (int j = 0; j < kNumJoints; ++j) s(state_index::kJointPositions + j) += 0.3 * uni(rng);
      InputVector u;
      for (int leg = 0; leg < kNumLegs; ++leg) {
        u.segment<3>(input_index::contactForce(leg)) << 50 * uni(rng), 50 * uni(rng),
            100 + 50 * uni(rng);
      }
      for (int j = 0; j < kNumJoints; ++j) u(input_index::kJointVelocities + j) = n(rng);
      states.push_back(s);
      inputs.push_back(u);
    }
  }
};

const CentroidalFixture& fixture() {
  static const CentroidalFixture fx;
  return fx;
}

/// One CentroidalDynamics per model kind, shared by the benchmarks (each runs on its own).
CentroidalDynamics& dynamics(CentroidalModelKind kind) {
  const CentroidalFixture& fx = fixture();
  static CentroidalDynamics full(fx.model, fx.legs, CentroidalModelKind::kFullCentroidal);
  static CentroidalDynamics srbd(fx.model, fx.legs, CentroidalModelKind::kSingleRigidBody);
  return kind == CentroidalModelKind::kFullCentroidal ? full : srbd;
}

void benchFlowMap(benchmark::State& state, CentroidalModelKind kind) {
  const CentroidalFixture& fx = fixture();
  CentroidalDynamics& dyn = dynamics(kind);
  static std::size_t i = 0;
  for (auto _ : state) {
    i = (i + 1) % fx.states.size();
    benchmark::DoNotOptimize(dyn.flowMap(fx.states[i], fx.inputs[i]).data());
  }
}

void benchJacobians(benchmark::State& state, CentroidalModelKind kind) {
  const CentroidalFixture& fx = fixture();
  CentroidalDynamics& dyn = dynamics(kind);
  static StateVector f;
  static StateMatrix dfds;
  static StateInputMatrix dfdu;
  static std::size_t i = 0;
  for (auto _ : state) {
    i = (i + 1) % fx.states.size();
    dyn.linearize(fx.states[i], fx.inputs[i], f, dfds, dfdu);
    benchmark::DoNotOptimize(dfds.data());
    benchmark::DoNotOptimize(dfdu.data());
  }
}

/// linearize() plus the four foot-velocity linearizations (3 × (1 + 24 + 24) each) that the
/// equality constraints need at a node, at the same point (so the feet reuse the cache).
void benchJacobiansWithFeet(benchmark::State& state, CentroidalModelKind kind) {
  const CentroidalFixture& fx = fixture();
  CentroidalDynamics& dyn = dynamics(kind);
  static StateVector f;
  static StateMatrix dfds;
  static StateInputMatrix dfdu;
  static Eigen::Vector3d v_WF;
  static Matrix3xState dv_ds;
  static Matrix3xInput dv_du;
  static std::size_t i = 0;
  for (auto _ : state) {
    i = (i + 1) % fx.states.size();
    dyn.linearize(fx.states[i], fx.inputs[i], f, dfds, dfdu);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      dyn.footVelocityLinearization(fx.states[i], fx.inputs[i], leg, v_WF, dv_ds, dv_du);
      benchmark::DoNotOptimize(dv_ds.data());
      benchmark::DoNotOptimize(dv_du.data());
    }
    benchmark::DoNotOptimize(dfds.data());
  }
}

/// The alternative: forward-mode AD (AutoDiffScalar, 48 fixed directions) through the
/// rigid-body model's generic CMM / kinematics (centroidal_dynamics_reference.h).
void benchAutoDiffReference(benchmark::State& state, CentroidalModelKind kind) {
  const CentroidalFixture& fx = fixture();
  static CentroidalDynamics srbd(fx.model, fx.legs, CentroidalModelKind::kSingleRigidBody);
  static CentroidalDynamicsAutoDiff ad_full(fx.model, CentroidalModelKind::kFullCentroidal,
                                            srbd.comNominalInBase(), srbd.inertiaNominalInBase());
  static CentroidalDynamicsAutoDiff ad_srbd(fx.model, CentroidalModelKind::kSingleRigidBody,
                                            srbd.comNominalInBase(), srbd.inertiaNominalInBase());
  CentroidalDynamicsAutoDiff& ad = kind == CentroidalModelKind::kFullCentroidal ? ad_full : ad_srbd;
  static StateVector f;
  static StateMatrix dfds;
  static StateInputMatrix dfdu;
  static std::size_t i = 0;
  for (auto _ : state) {
    i = (i + 1) % fx.states.size();
    ad.linearize(fx.states[i], fx.inputs[i], &f, &dfds, &dfdu);
    benchmark::DoNotOptimize(dfds.data());
    benchmark::DoNotOptimize(dfdu.data());
  }
}

/// One RK4 interval (dt = 0.015 s) with its exact sensitivities A, B: 4 linearize() calls and
/// the chain-rule products of rk4.h, i.e. the dynamics part of one node of the LQ approximation,
/// set up as the LQ approximation does it (LocomotionWorkspace): one integrator per dynamics
/// object, with the flag that lets later calls rewrite only the varying Jacobian rows.
void benchRk4Sensitivities(benchmark::State& state, CentroidalModelKind kind) {
  struct Integrator {
    CentroidalRk4 rk4;
    bool constant_rows_written = false;
    StateVector s_next;
    StateMatrix A;
    StateInputMatrix B;
  };
  static Integrator integrators[2];
  Integrator& in = integrators[kind == CentroidalModelKind::kSingleRigidBody ? 0 : 1];
  const CentroidalFixture& fx = fixture();
  CentroidalRk4Adapter adapter{&dynamics(kind), &in.constant_rows_written};
  static std::size_t i = 0;
  for (auto _ : state) {
    i = (i + 1) % fx.states.size();
    in.rk4.stepWithSensitivities(adapter, fx.states[i], fx.inputs[i], 0.015, &in.s_next, &in.A,
                                 &in.B);
    benchmark::DoNotOptimize(in.A.data());
    benchmark::DoNotOptimize(in.B.data());
  }
}

}  // namespace
}  // namespace legged_nmpc

using legged_nmpc::CentroidalModelKind;

static void BM_CentroidalDynamicsSrbd(benchmark::State& state) {
  legged_nmpc::benchFlowMap(state, CentroidalModelKind::kSingleRigidBody);
}
static void BM_CentroidalDynamicsFull(benchmark::State& state) {
  legged_nmpc::benchFlowMap(state, CentroidalModelKind::kFullCentroidal);
}
static void BM_CentroidalDynamicsJacobiansSrbd(benchmark::State& state) {
  legged_nmpc::benchJacobians(state, CentroidalModelKind::kSingleRigidBody);
}
static void BM_CentroidalDynamicsJacobiansFull(benchmark::State& state) {
  legged_nmpc::benchJacobians(state, CentroidalModelKind::kFullCentroidal);
}
static void BM_CentroidalDynamicsJacobiansWithFeetSrbd(benchmark::State& state) {
  legged_nmpc::benchJacobiansWithFeet(state, CentroidalModelKind::kSingleRigidBody);
}
static void BM_CentroidalDynamicsJacobiansWithFeetFull(benchmark::State& state) {
  legged_nmpc::benchJacobiansWithFeet(state, CentroidalModelKind::kFullCentroidal);
}

static void BM_CentroidalDynamicsJacobiansAutoDiffSrbd(benchmark::State& state) {
  legged_nmpc::benchAutoDiffReference(state, CentroidalModelKind::kSingleRigidBody);
}
static void BM_CentroidalDynamicsJacobiansAutoDiffFull(benchmark::State& state) {
  legged_nmpc::benchAutoDiffReference(state, CentroidalModelKind::kFullCentroidal);
}

// f alone is well under a microsecond: time batches of 100 calls.
LEGGED_NMPC_BENCHMARK_BATCH(BM_CentroidalDynamicsSrbd, 100);
LEGGED_NMPC_BENCHMARK_BATCH(BM_CentroidalDynamicsFull, 100);
LEGGED_NMPC_BENCHMARK(BM_CentroidalDynamicsJacobiansSrbd);
LEGGED_NMPC_BENCHMARK(BM_CentroidalDynamicsJacobiansFull);
LEGGED_NMPC_BENCHMARK(BM_CentroidalDynamicsJacobiansWithFeetSrbd);
LEGGED_NMPC_BENCHMARK(BM_CentroidalDynamicsJacobiansWithFeetFull);
static void BM_Rk4SensitivitiesSrbd(benchmark::State& state) {
  legged_nmpc::benchRk4Sensitivities(state, CentroidalModelKind::kSingleRigidBody);
}
static void BM_Rk4SensitivitiesFull(benchmark::State& state) {
  legged_nmpc::benchRk4Sensitivities(state, CentroidalModelKind::kFullCentroidal);
}
LEGGED_NMPC_BENCHMARK(BM_Rk4SensitivitiesSrbd);
LEGGED_NMPC_BENCHMARK(BM_Rk4SensitivitiesFull);
// The AD baseline is slow: fewer repetitions keep the suite short.
BENCHMARK(BM_CentroidalDynamicsJacobiansAutoDiffSrbd)->Apply([](benchmark::internal::Benchmark* b) {
  legged_nmpc::bench::configure(b, 200);
});
BENCHMARK(BM_CentroidalDynamicsJacobiansAutoDiffFull)->Apply([](benchmark::internal::Benchmark* b) {
  legged_nmpc::bench::configure(b, 200);
});
