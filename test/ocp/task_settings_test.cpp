#include "legged_nmpc/ocp/task_settings.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "ocp/locomotion_test_setup.h"

namespace legged_nmpc {
namespace {

std::string taskYaml() {
  std::ifstream in(test::sourcePath("config/anymal_c/task.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TaskSettings loadText(const std::string& text) {
  return loadTaskSettings(ConfigNode::loadString(text, "task.yaml"));
}

void expectError(const std::string& text, const std::string& fragment) {
  try {
    loadText(text);
    ADD_FAILURE() << "no error, expected one mentioning '" << fragment << "'";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("task.yaml"), std::string::npos) << e.what();
  }
}

TEST(TaskSettings, FileHoldsTheReferenceValues) {
  const TaskSettings s = loadTaskSettings(test::sourcePath("config/anymal_c/task.yaml"));
  EXPECT_EQ(s.horizon, 1.0);
  EXPECT_EQ(s.time_step, 0.015);
  EXPECT_EQ(s.numIntervals(), 67);
  EXPECT_EQ(s.centroidal_model, CentroidalModelKind::kSingleRigidBody);
  EXPECT_EQ(s.weights.com_velocity, Eigen::Vector3d(15, 15, 30));
  EXPECT_EQ(s.weights.angular_momentum, Eigen::Vector3d(5, 10, 10));
  EXPECT_EQ(s.weights.base_position, Eigen::Vector3d(500, 500, 500));
  EXPECT_EQ(s.weights.base_orientation, Eigen::Vector3d(100, 200, 200));
  EXPECT_EQ(s.weights.joint_positions, (Eigen::Matrix<double, 12, 1>::Constant(20.0)));
  EXPECT_EQ(s.weights.input_scaling, 1e-3);
  EXPECT_EQ(s.weights.contact_forces, (Eigen::Matrix<double, 12, 1>::Constant(1.0)));
  EXPECT_EQ(s.weights.foot_velocities, (Eigen::Matrix<double, 12, 1>::Constant(5000.0)));
  EXPECT_EQ(s.barrier.mu, 0.1);
  EXPECT_EQ(s.barrier.delta, 5.0);
  EXPECT_TRUE(s.barrier_recentering);
  EXPECT_EQ(s.friction_cone.friction_coefficient, 0.5);
  EXPECT_EQ(s.friction_cone.regularization, 25.0);
  EXPECT_EQ(s.friction_cone_curvature, BarrierCurvature::kGaussNewton);
  EXPECT_TRUE(s.joint_limits.position);
  EXPECT_TRUE(s.joint_limits.velocity);
  EXPECT_EQ(s.swing.liftoff_velocity, 0.2);
  EXPECT_EQ(s.swing.touchdown_velocity, -0.4);
  EXPECT_EQ(s.swing.swing_height, 0.1);
  EXPECT_EQ(s.commands.max_forward_velocity, 1.0);
  // The aggregate's defaults are the file's values.
  const TaskSettings d;
  EXPECT_EQ(d.weights.foot_velocities, s.weights.foot_velocities);
  EXPECT_EQ(d.horizon, s.horizon);
  EXPECT_EQ(d.barrier.delta, s.barrier.delta);
  EXPECT_EQ(d.barrier_recentering, s.barrier_recentering);
}

TEST(TaskSettings, StrictErrorsNameFileAndKey) {
  const std::string good = taskYaml();
  ASSERT_NO_THROW(loadText(good));
  expectError(std::regex_replace(good, std::regex("horizon: 1.0"), "horizont: 1.0"), "horizon");
  expectError(good + "\nextra_key: 1\n", "extra_key");
  expectError(std::regex_replace(good, std::regex("centroidal_model: srbd"),
                                 "centroidal_model: rigid"),
              "centroidal_model");
  expectError(std::regex_replace(good, std::regex("com_velocity: \\[15.0, 15.0, 30.0\\]"),
                                 "com_velocity: [15.0, 15.0]"),
              "com_velocity");
  expectError(std::regex_replace(good, std::regex("joint_positions: \\[20.0, 20.0, 20.0,"),
                                 "joint_positions: [20.0, 20.0,"),
              "joint_positions");
  expectError(std::regex_replace(good, std::regex("scaling: 1.0e-3"), "scaling: -1"), "scaling");
  expectError(std::regex_replace(good, std::regex("mu: 0.1"), "mu: abc"), "mu");
  expectError(std::regex_replace(good, std::regex("delta: 5.0"), "delta: 0"), "delta");
  expectError(std::regex_replace(good, std::regex("recentering: true"), "recentering: maybe"),
              "recentering");
  expectError(std::regex_replace(good, std::regex("curvature: gauss_newton"), "curvature: newton"),
              "curvature");
  expectError(std::regex_replace(good, std::regex("position: true"), "position: maybe"),
              "position");
  expectError(std::regex_replace(good, std::regex("  swing_height: 0.1\n"), ""), "swing_height");
  expectError(std::regex_replace(good, std::regex("max_yaw_rate: 1.0"), "max_yaw_rate: 0"),
              "max_yaw_rate");
  expectError(std::regex_replace(good, std::regex("time_step: 0.015"), "time_step: 2.0"),
              "time_step");
}

TEST(TaskSettings, ModelKindNames) {
  EXPECT_EQ(parseCentroidalModelKind("srbd"), CentroidalModelKind::kSingleRigidBody);
  EXPECT_EQ(parseCentroidalModelKind("full"), CentroidalModelKind::kFullCentroidal);
  EXPECT_EQ(parseCentroidalModelKind("full_centroidal"), CentroidalModelKind::kFullCentroidal);
  EXPECT_THROW(parseCentroidalModelKind("x"), std::invalid_argument);
  TaskSettings s;
  s.time_step = -1.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace legged_nmpc
