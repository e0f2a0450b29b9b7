// Cost of one simulator step at 1 kHz (the closed loop's fixed cost per millisecond of
// simulated time): MujocoSim::step with all readouts, against MuJoCo's bare mj_step on the same
// standing robot, so that the wrapper's overhead (readout kinematics, contact forces, noise)
// is visible.

#include <mujoco/mujoco.h>

#include "bench_common.h"
#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/sim/mujoco_sim.h"

namespace legged_nmpc {
namespace {

const std::string kSourceDir = LEGGED_NMPC_SOURCE_DIR;

const MujocoSim::Vector12& defaultJoints() {
  static const MujocoSim::Vector12 q =
      loadLegFrames(kSourceDir + "/config/anymal_c/robot.yaml").default_joint_positions;
  return q;
}

// A robot standing under a joint PD for 1 s (four foot contacts), noise on.
MujocoSim& standingSim() {
  static MujocoSim* sim = [] {
    SimSettings settings;
    settings.sensor_noise = true;
    auto* s = new MujocoSim(kSourceDir + "/urdf/scene.xml", settings);
    s->resetStanding(defaultJoints());
    for (int k = 0; k < 1000; ++k) {
      s->step(300.0 * (defaultJoints() - s->jointPositions()) - 10.0 * s->jointVelocities());
    }
    return s;
  }();
  return *sim;
}

void BM_MujocoSimStepStanding(benchmark::State& state) {
  MujocoSim& sim = standingSim();
  for (auto _ : state) {
    const MujocoSim::Vector12 tau =
        300.0 * (defaultJoints() - sim.sensors().q_joints) - 10.0 * sim.sensors().v_joints;
    benchmark::DoNotOptimize(sim.step(tau));
    benchmark::DoNotOptimize(sim.contacts().f_W[0].z());
  }
}
LEGGED_NMPC_BENCHMARK(BM_MujocoSimStepStanding);

// The same state, MuJoCo alone (copy of the wrapper's model and data).
void BM_MujocoBareStepStanding(benchmark::State& state) {
  static mjModel* m = mj_copyModel(nullptr, standingSim().mujocoModel());
  static mjData* d = mj_copyData(nullptr, m, standingSim().mujocoData());
  for (auto _ : state) {
    for (int i = 0; i < 12; ++i) {
      d->ctrl[i] = 300.0 * (defaultJoints()(i) - d->qpos[7 + i]) - 10.0 * d->qvel[6 + i];
    }
    mj_step(m, d);
    benchmark::DoNotOptimize(d->qpos[2]);
  }
}
LEGGED_NMPC_BENCHMARK(BM_MujocoBareStepStanding);

}  // namespace
}  // namespace legged_nmpc
