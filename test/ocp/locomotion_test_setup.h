#pragma once
/// @file locomotion_test_setup.h
/// Shared set-up of the locomotion OCP tests: the ANYmal C model, task and gaits from the
/// source tree, and finite-difference helpers.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <functional>
#include <random>
#include <string>

#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/model/model.h"
#include "legged_nmpc/ocp/dynamics/centroidal_dynamics.h"
#include "legged_nmpc/ocp/gait/gait.h"
#include "legged_nmpc/ocp/gait/gait_schedule.h"
#include "legged_nmpc/ocp/task_settings.h"

namespace legged_nmpc::test {

inline std::string sourcePath(const std::string& relative) {
  return std::string(LEGGED_NMPC_SOURCE_DIR) + "/" + relative;
}

/// Model, legs, task and gaits of ANYmal C, loaded once per test executable.
struct AnymalSetup {
  LegFrames legs;
  RobotModel model;
  TaskSettings task;
  GaitLibrary gaits;

  static const AnymalSetup& get() {
    static const AnymalSetup setup;
    return setup;
  }

 private:
  AnymalSetup()
      : legs(loadLegFrames(sourcePath("config/anymal_c/robot.yaml"))),
        model(loadRobotModel(legs.urdf_path, legs)),
        task(loadTaskSettings(sourcePath("config/anymal_c/task.yaml"))),
        gaits(loadGaitLibrary(sourcePath("config/anymal_c/gaits.yaml"))) {}
};

/// Central-difference Jacobian (m × n) of f: R^n → R^m at x with step h.
inline Eigen::MatrixXd numericalJacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    J.col(i) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

/// Relative error ‖a − b‖_max / max(1, ‖b‖_max).
inline double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

/// Both centroidal models, for INSTANTIATE_TEST_SUITE_P(Kinds, Suite, kModelKinds, modelKindName).
inline const auto kModelKinds = ::testing::Values(CentroidalModelKind::kSingleRigidBody,
                                                  CentroidalModelKind::kFullCentroidal);

/// Test-name suffix of a model kind: "Srbd" or "Full".
inline std::string modelKindName(
    const ::testing::TestParamInfo<CentroidalModelKind>& info) {
  return info.param == CentroidalModelKind::kSingleRigidBody ? "Srbd" : "Full";
}

}  // namespace legged_nmpc::test
