// A downstream program built against the INSTALLED legged_nmpc package (find_package +
// legged_nmpc::core): loads the robot, prints mass, CoM at the standing configuration and the
// foot positions, and "consumer OK" if the mass is ANYmal C's.
//   consumer <urdf> <robot.yaml>
#include <cmath>
#include <cstdio>
#include <exception>

#include "legged_nmpc/model/model.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s <urdf> <robot.yaml>\n", argv[0]);
    return 2;
  }
  try {
    const legged_nmpc::LegFrames legs = legged_nmpc::loadLegFrames(argv[2]);
    const legged_nmpc::RobotModel model = legged_nmpc::loadRobotModel(argv[1], legs);
    legged_nmpc::RobotData data(model);
    const Eigen::VectorXd q = legged_nmpc::neutralConfiguration(model, legs);
    const Eigen::Vector3d com = legged_nmpc::centerOfMass(model, data, q);
    std::printf("mass %.4f kg\n", model.totalMass());
    std::printf("CoM at standing: %.4f %.4f %.4f\n", com.x(), com.y(), com.z());
    const auto& feet = legged_nmpc::footPositions(model, data);
    for (int leg = 0; leg < model.numLegs(); ++leg) {
      std::printf("%s foot: %.4f %.4f %.4f\n", model.legNames()[leg].c_str(), feet[leg].x(),
                  feet[leg].y(), feet[leg].z());
    }
    if (std::abs(model.totalMass() - 52.13) > 0.05) {
      std::fprintf(stderr, "unexpected mass %.4f (expected about 52.13 kg)\n", model.totalMass());
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer failed: %s\n", e.what());
    return 1;
  }
  std::printf("consumer OK\n");
  return 0;
}
