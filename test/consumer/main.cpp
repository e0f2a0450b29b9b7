// A small controller of its own, built against the INSTALLED legged_nmpc package only
// (find_package + legged_nmpc::core, plain CMake, no ROS): it loads the robot and the settings
// from the installed share directory, builds the MPC, runs one update on a standing state with
// a trot command, reads the policy at two times and checks what a controller relies on:
//  * before the trot starts (the gait switch waits for the first cycle boundary of the standing
//    gait at or after mpc.yaml's gait_switch_lead_time, so the plan still stands there) all four
//    feet are planned in contact and their vertical forces carry the robot's weight m g within
//    1 % (standing, the base barely accelerates vertically);
//  * once the trot runs, the planned contacts are one diagonal pair and the swing feet carry no
//    force;
//  * the plan moves forward, as the command asks.
// Prints "consumer OK" on success (test/consumer/run_consumer_test.cmake looks for it).
//   consumer <share dir>   (e.g. <prefix>/share/legged_nmpc)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "legged_nmpc/model/model.h"
#include "legged_nmpc/mpc/mpc.h"
#include "legged_nmpc/mpc/mpc_settings.h"
#include "legged_nmpc/ocp/gait/gait.h"
#include "legged_nmpc/ocp/locomotion_problem.h"
#include "legged_nmpc/ocp/reference/reference_generator.h"
#include "legged_nmpc/ocp/task_settings.h"

namespace {

int failures = 0;

void check(bool ok, const char* what, double got, double expected) {
  std::printf("%-58s %10.4f (expected %.4f) %s\n", what, got, expected, ok ? "ok" : "FAILED");
  if (!ok) ++failures;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace legged_nmpc;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <installed share dir, e.g. prefix/share/legged_nmpc>\n",
                 argv[0]);
    return 2;
  }
  const std::string share = argv[1];
  try {
    const LegFrames legs = loadLegFrames(share + "/config/anymal_c/robot.yaml");
    const RobotModel model = loadRobotModel(share + "/urdf/anymal_c.urdf", legs);
    const TaskSettings task = loadTaskSettings(share + "/config/anymal_c/task.yaml");
    const GaitLibrary gaits = loadGaitLibrary(share + "/config/anymal_c/gaits.yaml");
    const MpcSettings settings = loadMpcSettings(share + "/config/anymal_c/mpc.yaml");
    Mpc mpc(model, legs, task, gaits, settings);

    const double t0 = 0.0;
    double switch_time = 0.0;
    if (mpc.requestGait("trot", t0, &switch_time) != MpcStatus::kOk) {
      std::fprintf(stderr, "requestGait: %s\n", mpc.lastError().c_str());
      return 1;
    }
    mpc.setCommand({0.5, 0.0, 0.0});
    const StateVector standing = mpc.problem().standingState();
    const Policy& policy = mpc.update(t0, standing);
    if (mpc.info().status != MpcStatus::kOk) {
      std::fprintf(stderr, "update failed: %s\n", mpc.lastError().c_str());
      return 1;
    }
    const double weight = model.totalMass() * ReferenceGenerator::kGravityAcceleration;
    std::printf("mass %.4f kg, weight %.2f N, trot starts at %.3f s\n", model.totalMass(),
                weight, switch_time);
    check(std::abs(model.totalMass() - 52.13) < 0.05, "total mass (kg)", model.totalMass(),
          52.13);

    const auto verticalForce = [](const PolicySample& p, int leg) {
      return p.u(input_index::contactForce(leg) + 2);
    };
    PolicySample stand;
    policy.evaluate(0.5 * switch_time, &stand);
    check(stand.contacts.numStance() == 4, "stance: feet planned in contact",
          stand.contacts.numStance(), 4);
    double fz = 0.0;
    for (int leg = 0; leg < kNumLegs; ++leg) fz += verticalForce(stand, leg);
    check(std::abs(fz - weight) <= 0.01 * weight, "stance: sum of planned f_z (N)", fz, weight);

    // Half a trot phase after the switch: one diagonal pair in contact.
    const Gait& trot = gaits.at("trot");
    PolicySample step;
    policy.evaluate(switch_time + 0.5 * trot.switching_times()[1], &step);
    const bool diagonal =
        step.contacts.numStance() == 2 &&
        step.contacts.inContact(0) == step.contacts.inContact(3) &&
        step.contacts.inContact(1) == step.contacts.inContact(2);
    check(diagonal, "trot: one diagonal pair planned in contact (1 = yes)", diagonal ? 1 : 0, 1);
    double f_swing = 0.0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!step.contacts.inContact(leg)) {
        f_swing = std::max(f_swing, step.u.segment<3>(input_index::contactForce(leg)).norm());
      }
    }
    check(f_swing <= 1e-6 * weight, "trot: largest swing-foot force (N)", f_swing, 0.0);

    PolicySample end;
    policy.evaluate(policy.endTime(), &end);
    const double vx_end = end.x(state_index::kComVelocity);
    check(vx_end > 0.25, "plan's forward CoM velocity at the horizon end (m/s)", vx_end, 0.5);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer failed: %s\n", e.what());
    return 1;
  }
  if (failures > 0) {
    std::fprintf(stderr, "consumer: %d check(s) failed\n", failures);
    return 1;
  }
  std::printf("consumer OK\n");
  return 0;
}
