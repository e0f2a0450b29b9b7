/// legged_nmpc_model_report — prints what the controller believes about the robot: total mass,
/// centre of mass and composite inertia at the standing posture, nominal foot positions, joint
/// limits. A quick check that a URDF + robot.yaml pair is what you think it is.
///
///   legged_nmpc_model_report [ROBOT_YAML] [--urdf URDF]
///
/// Defaults to the installed config/anymal_c/robot.yaml (or the source tree's).

#include <sys/stat.h>

#include <cstdio>
#include <exception>
#include <string>

#include "legged_nmpc/model/model.h"

namespace {

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string defaultRobotYaml() {
  const std::string installed = std::string(LEGGED_NMPC_SHARE_DIR) + "/config/anymal_c/robot.yaml";
  if (exists(installed)) return installed;
  return std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/robot.yaml";
}

void usage() {
  std::printf("usage: legged_nmpc_model_report [ROBOT_YAML] [--urdf URDF]\n");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace legged_nmpc;
  std::string robot_yaml;
  std::string urdf;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      usage();
      return 0;
    } else if (arg == "--urdf" && i + 1 < argc) {
      urdf = argv[++i];
    } else if (!arg.empty() && arg[0] != '-' && robot_yaml.empty()) {
      robot_yaml = arg;
    } else {
      std::fprintf(stderr, "error: unexpected argument '%s'\n", arg.c_str());
      usage();
      return 2;
    }
  }
  if (robot_yaml.empty()) robot_yaml = defaultRobotYaml();

  try {
    const LegFrames legs = loadLegFrames(robot_yaml);
    if (urdf.empty()) urdf = legs.urdf_path;
    const RobotModel model = loadRobotModel(urdf, legs);
    RobotData data(model);
    const Eigen::VectorXd q = neutralConfiguration(model, legs);

    std::printf("legged_nmpc model report\n");
    std::printf("  robot.yaml  %s\n  URDF        %s\n\n", robot_yaml.c_str(), urdf.c_str());
    std::printf("bodies after merging fixed joints: %d (1 floating base + %d joints), legs: %d\n",
                model.numBodies(), model.nj(), model.numLegs());
    for (int b = 0; b < model.numBodies(); ++b) {
      std::printf("  %-10s %8.4f kg\n", model.bodyName(b).c_str(), model.bodyInertia(b).mass);
    }
    std::printf("total mass: %.5f kg   weight: %.2f N   per foot when standing: %.2f N\n\n",
                model.totalMass(), model.totalMass() * kGravity,
                model.totalMass() * kGravity / model.numLegs());

    centroidalMomentumMatrix(model, data, q);
    const Eigen::Vector3d p_com = data.com;
    const Eigen::Vector3d c_B = p_com - q.head<3>();  // level base: world axes = base axes
    std::printf("standing posture: base at z = %.3f m, joints (HAA, HFE, KFE per leg):\n",
                legs.nominal_base_height);
    for (int l = 0; l < model.numLegs(); ++l) {
      std::printf("  %s  % .3f % .3f % .3f\n", model.legNames()[l].c_str(),
                  q(6 + 3 * l), q(7 + 3 * l), q(8 + 3 * l));
    }
    std::printf("centre of mass (base frame): [% .5f % .5f % .5f] m\n", c_B.x(), c_B.y(),
                c_B.z());
    std::printf("composite inertia about the CoM (base frame, kg m^2):\n");
    for (int r = 0; r < 3; ++r) {
      std::printf("  [% .5f % .5f % .5f]\n", data.I_com(r, 0), data.I_com(r, 1), data.I_com(r, 2));
    }

    forwardKinematics(model, data, q);
    const auto& feet = footPositions(model, data);
    std::printf("\nnominal foot positions (base frame, m)      world z at the nominal height\n");
    for (int l = 0; l < model.numLegs(); ++l) {
      const Eigen::Vector3d p_B = feet[l] - q.head<3>();
      std::printf("  %-8s [% .5f % .5f % .5f]      % .5f\n", legs.foot_frames[l].c_str(),
                  p_B.x(), p_B.y(), p_B.z(), feet[l].z());
    }

    std::printf("\njoint limits            position [rad]        velocity   effort\n");
    for (int j = 0; j < model.nj(); ++j) {
      std::printf("  %-8s  [% 8.3f, % 8.3f]   %6.2f rad/s  %5.1f N m\n",
                  model.jointNames()[j].c_str(), model.jointPositionLower()(j),
                  model.jointPositionUpper()(j), model.jointVelocityLimit()(j),
                  model.jointEffortLimit()(j));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
