#include "legged_nmpc/ocp/dynamics/centroidal_dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>

#include "allocation_counter.h"
#include "legged_nmpc/model/model.h"
#include "ocp/centroidal_test_robot.h"

namespace legged_nmpc {
namespace {

using testing::AnymalC;
using testing::randomInput;
using testing::randomState;

constexpr CentroidalModelKind kKinds[] = {CentroidalModelKind::kFullCentroidal,
                                          CentroidalModelKind::kSingleRigidBody};

const AnymalC& robot() {
  static const AnymalC r;
  return r;
}

/// Configuration q = [p_WB, θ, q_j] (18) of a state.
Eigen::VectorXd configurationOf(const StateVector& s) {
  Eigen::VectorXd q(18);
  q << s.segment<3>(state_index::kBasePosition), s.segment<3>(state_index::kBaseOrientation),
      s.segment<kNumJoints>(state_index::kJointPositions);
  return q;
}

/// Central differences of g (n outputs) w.r.t. x (n × x.size()).
Eigen::MatrixXd centralDifference(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& g,
                                  const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd g0 = g(x);
  Eigen::MatrixXd J(g0.size(), x.size());
  for (int k = 0; k < x.size(); ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp(k) += h;
    xm(k) -= h;
    J.col(k) = (g(xp) - g(xm)) / (2 * h);
  }
  return J;
}

/// max_ij |J − J_fd| / max(1, |J_ij|): the relative error of the brief (≤ 1e-6).
double relativeError(const Eigen::MatrixXd& J, const Eigen::MatrixXd& J_fd) {
  return ((J - J_fd).array().abs() / J.array().abs().max(1.0)).maxCoeff();
}

class CentroidalDynamicsKinds : public ::testing::TestWithParam<CentroidalModelKind> {};

TEST_P(CentroidalDynamicsKinds, DynamicsJacobiansMatchCentralDifferences) {
  const AnymalC& r = robot();
  CentroidalDynamics dyn(r.model, r.legs, GetParam());
  CentroidalDynamics probe(r.model, r.legs, GetParam());
  std::mt19937 rng(101 + static_cast<int>(GetParam()));
  double worst_s = 0.0, worst_u = 0.0;
  for (int trial = 0; trial < 60; ++trial) {
    const StateVector s = randomState(r.model, rng);
    const InputVector u = randomInput(rng);
    StateVector f;
    StateMatrix dfds;
    StateInputMatrix dfdu;
    dyn.linearize(s, u, f, dfds, dfdu);
    EXPECT_LT((f - probe.flowMap(s, u)).norm(), 1e-13 * (1 + f.norm()));
    // The documented sparsity, exactly.
    EXPECT_TRUE(dfds.topRows<3>().isZero(0.0));
    EXPECT_TRUE(dfds.bottomRows<kNumJoints>().isZero(0.0));
    EXPECT_TRUE(dfds.middleCols<3>(state_index::kBasePosition).isZero(0.0));
    for (int leg = 0; leg < kNumLegs; ++leg) {
      EXPECT_EQ(Eigen::Matrix3d(dfdu.block<3, 3>(0, input_index::contactForce(leg))),
                Eigen::Matrix3d::Identity() / dyn.mass());
    }
    EXPECT_TRUE((dfdu.block<3, kNumJoints>(0, input_index::kJointVelocities).isZero(0.0)));
    EXPECT_TRUE((dfdu.block<kNumJoints, kNumJoints>(state_index::kJointPositions, 0).isZero(0.0)));
    EXPECT_EQ(Eigen::MatrixXd(dfdu.block<kNumJoints, kNumJoints>(state_index::kJointPositions,
                                                                 input_index::kJointVelocities)),
              Eigen::MatrixXd::Identity(kNumJoints, kNumJoints));
    const Eigen::MatrixXd dfds_fd = centralDifference(
        [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return probe.flowMap(x, u); }, s);
    const Eigen::MatrixXd dfdu_fd = centralDifference(
        [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return probe.flowMap(s, x); }, u);
    const double es = relativeError(dfds, dfds_fd), eu = relativeError(dfdu, dfdu_fd);
    worst_s = std::max(worst_s, es);
    worst_u = std::max(worst_u, eu);
    ASSERT_LT(es, 1e-6) << "trial " << trial << "\n"
                        << (dfds - dfds_fd).cwiseAbs().format(Eigen::IOFormat(2));
    ASSERT_LT(eu, 1e-6) << "trial " << trial << "\n"
                        << (dfdu - dfdu_fd).cwiseAbs().format(Eigen::IOFormat(2));
  }
  RecordProperty("worst_relative_error_dfds", ::testing::PrintToString(worst_s));
  RecordProperty("worst_relative_error_dfdu", ::testing::PrintToString(worst_u));
}

TEST_P(CentroidalDynamicsKinds, FootJacobiansMatchCentralDifferences) {
  const AnymalC& r = robot();
  CentroidalDynamics dyn(r.model, r.legs, GetParam());
  CentroidalDynamics probe(r.model, r.legs, GetParam());
  std::mt19937 rng(201 + static_cast<int>(GetParam()));
  for (int trial = 0; trial < 50; ++trial) {
    const StateVector s = randomState(r.model, rng);
    const InputVector u = randomInput(rng);
    StateVector f;
    StateMatrix dfds;
    StateInputMatrix dfdu;
    dyn.linearize(s, u, f, dfds, dfdu);  // the foot queries below then reuse the cached point
    for (int leg = 0; leg < kNumLegs; ++leg) {
      Matrix3xState dp_ds;
      dyn.footPositionJacobian(s, leg, dp_ds);
      const Eigen::MatrixXd dp_ds_fd = centralDifference(
          [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return probe.footPosition(x, leg); },
          s);
      ASSERT_LT(relativeError(dp_ds, dp_ds_fd), 1e-6) << "leg " << leg;
      // The (s, u) overloads read the kinematics cached by linearize(): the same values.
      Matrix3xState dp_ds_cached;
      dyn.footPositionJacobian(s, u, leg, dp_ds_cached);
      EXPECT_LT((dp_ds_cached - dp_ds).cwiseAbs().maxCoeff(), 1e-14) << "leg " << leg;
      EXPECT_LT((dyn.footPosition(s, u, leg) - probe.footPosition(s, leg)).norm(), 1e-14);

      Eigen::Vector3d v_WF;
      Matrix3xState dv_ds;
      Matrix3xInput dv_du;
      dyn.footVelocityLinearization(s, u, leg, v_WF, dv_ds, dv_du);
      EXPECT_LT((v_WF - probe.footVelocity(s, u, leg)).norm(), 1e-12);
      const Eigen::MatrixXd dv_ds_fd = centralDifference(
          [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
            return probe.footVelocity(x, u, leg);
          },
          s);
      const Eigen::MatrixXd dv_du_fd = centralDifference(
          [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
            return probe.footVelocity(s, x, leg);
          },
          u);
      ASSERT_LT(relativeError(dv_ds, dv_ds_fd), 1e-6) << "leg " << leg << " trial " << trial;
      ASSERT_LT(relativeError(dv_du, dv_du_fd), 1e-6) << "leg " << leg << " trial " << trial;
    }
  }
}

// The cache must never hand out the results of another point: interleave points and compare
// with a fresh object each time.
TEST_P(CentroidalDynamicsKinds, InterleavedPointsGiveFreshResults) {
  const AnymalC& r = robot();
  CentroidalDynamics dyn(r.model, r.legs, GetParam());
  std::mt19937 rng(301);
  const StateVector s1 = randomState(r.model, rng), s2 = randomState(r.model, rng);
  const InputVector u1 = randomInput(rng), u2 = randomInput(rng);
  for (const auto& [s, u] : {std::pair{s1, u1}, std::pair{s2, u2}, std::pair{s1, u2},
                             std::pair{s2, u1}, std::pair{s1, u1}}) {
    CentroidalDynamics fresh(r.model, r.legs, GetParam());
    StateVector f, f_fresh;
    StateMatrix A, A_fresh;
    StateInputMatrix B, B_fresh;
    const StateVector f_value = dyn.flowMap(s, u);
    dyn.linearize(s, u, f, A, B);
    fresh.linearize(s, u, f_fresh, A_fresh, B_fresh);
    EXPECT_EQ(f_value, f_fresh);
    EXPECT_EQ(f, f_fresh);
    EXPECT_EQ(A, A_fresh);
    EXPECT_EQ(B, B_fresh);
  }
}

// linearizeVaryingRows() into buffers a linearize() has filled rewrites only rows 3..11 and
// gives exactly what a full linearize() gives; rows outside 3..11 are the constants its doc
// names, and they are left untouched (a marker written there survives).
TEST_P(CentroidalDynamicsKinds, VaryingRowsLinearizationEqualsTheFullOne) {
  const AnymalC& r = robot();
  CentroidalDynamics dyn(r.model, r.legs, GetParam());
  CentroidalDynamics fresh(r.model, r.legs, GetParam());
  std::mt19937 rng(302);
  StateVector f, f_ref;
  StateMatrix A, A_ref;
  StateInputMatrix B, B_ref;
  dyn.linearize(randomState(r.model, rng), randomInput(rng), f, A, B);
  for (int trial = 0; trial < 4; ++trial) {
    const StateVector s = randomState(r.model, rng);
    const InputVector u = randomInput(rng);
    fresh.linearize(s, u, f_ref, A_ref, B_ref);
    dyn.linearizeVaryingRows(s, u, f, A, B);
    EXPECT_EQ(f, f_ref);
    EXPECT_EQ(A, A_ref);
    EXPECT_EQ(B, B_ref);
  }
  A(0, 0) = B(kStateDim - 1, 0) = 7.0;  // in constant rows
  dyn.linearizeVaryingRows(randomState(r.model, rng), randomInput(rng), f, A, B);
  EXPECT_EQ(A(0, 0), 7.0);
  EXPECT_EQ(B(kStateDim - 1, 0), 7.0);
  constexpr int begin = CentroidalDynamics::kVaryingRowBegin;
  constexpr int end = begin + CentroidalDynamics::kVaryingRowCount;
  EXPECT_EQ(A_ref.topRows(begin).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(A_ref.bottomRows(kStateDim - end).cwiseAbs().maxCoeff(), 0.0);
  Eigen::MatrixXd B_const = Eigen::MatrixXd::Zero(kStateDim, kInputDim);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    B_const.block(0, input_index::contactForce(leg), 3, 3).diagonal().setConstant(
        B_ref(0, input_index::contactForce(0)));
  }
  B_const.block(end, input_index::kJointVelocities, kNumJoints, kNumJoints).setIdentity();
  EXPECT_EQ(B_ref.topRows(begin), B_const.topRows(begin));
  EXPECT_EQ(B_ref.bottomRows(kStateDim - end), B_const.bottomRows(kStateDim - end));
  EXPECT_GT(B_ref(0, input_index::contactForce(0)), 0.0);
}

// An external force at the CoM adds f_ext / m to the CoM acceleration and nothing else (no
// torque, the same Jacobians); changing it invalidates the cached point.
TEST_P(CentroidalDynamicsKinds, ExternalForceShiftsOnlyTheCoMAcceleration) {
  const AnymalC& r = robot();
  CentroidalDynamics dyn(r.model, r.legs, GetParam());
  std::mt19937 rng(302);
  const StateVector s = randomState(r.model, rng);
  const InputVector u = randomInput(rng);
  StateVector f0, f1;
  StateMatrix A0, A1;
  StateInputMatrix B0, B1;
  dyn.linearize(s, u, f0, A0, B0);
  const Eigen::Vector3d f_ext(3.0, -2.0, -150.0);
  dyn.setExternalForce(f_ext);  // same (s, u): must not return the cached f
  EXPECT_EQ(dyn.externalForce(), f_ext);
  dyn.linearize(s, u, f1, A1, B1);
  StateVector expected = f0;
  expected.segment<3>(state_index::kComVelocity) += f_ext / dyn.mass();
  EXPECT_LT((f1 - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(A1, A0);
  EXPECT_EQ(B1, B0);
  dyn.setExternalForce(Eigen::Vector3d::Zero());
  EXPECT_EQ(dyn.flowMap(s, u), f0);
}

INSTANTIATE_TEST_SUITE_P(BothKinds, CentroidalDynamicsKinds, ::testing::ValuesIn(kKinds),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// The full model against the rigid-body model: mass, CoM, feet, and the base twist
// A_b⁻¹ (h − A_j v_j) that must round-trip through h = A(q) v.
TEST(CentroidalDynamics, FullModelAgreesWithRigidBodyModel) {
  const AnymalC& r = robot();
  CentroidalDynamics dyn(r.model, r.legs, CentroidalModelKind::kFullCentroidal);
  RobotData data(r.model);
  EXPECT_NEAR(dyn.mass(), r.model.totalMass(), 1e-12);
  std::mt19937 rng(401);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    StateVector s = randomState(r.model, rng);
    InputVector u = randomInput(rng);
    const Eigen::VectorXd q = configurationOf(s);
    Eigen::VectorXd v(18);
    for (int i = 0; i < 18; ++i) v(i) = n(rng);
    v.tail<kNumJoints>() = u.segment<kNumJoints>(input_index::kJointVelocities);
    const Eigen::Matrix<double, 6, 1> h = centroidalMomentum(r.model, data, q, v);
    s.segment<3>(state_index::kComVelocity) = h.head<3>() / dyn.mass();
    s.segment<3>(state_index::kAngularMomentum) = h.tail<3>() / dyn.mass();

    // Base twist round trip and the kinematic rows of f.
    const Eigen::Matrix<double, 6, 1> twist = dyn.baseTwist(s, u);
    EXPECT_LT((twist - v.head<6>()).norm(), 1e-10 * (1 + v.head<6>().norm()));
    EXPECT_LT((twist - baseTwistFromMomentum(r.model, data, q, h, v.tail<kNumJoints>().eval()))
                  .norm(),
              1e-10);
    const StateVector f = dyn.flowMap(s, u);
    const Eigen::Vector3d theta = s.segment<3>(state_index::kBaseOrientation);
    EXPECT_LT((f.segment<3>(state_index::kBasePosition) - v.head<3>()).norm(), 1e-10);
    EXPECT_LT((f.segment<3>(state_index::kBaseOrientation) -
               inverseAngularVelocityMapWorldZyx(theta) * v.segment<3>(3))
                  .norm(),
              1e-9);
    EXPECT_EQ(f.segment<kNumJoints>(state_index::kJointPositions),
              u.segment<kNumJoints>(input_index::kJointVelocities));

    // CoM, feet, foot velocities J_WF v.
    const Eigen::Vector3d p_WC = centerOfMass(r.model, data, q);
    EXPECT_LT((dyn.comPosition(s) - p_WC).norm(), 1e-12);
    const auto& J_WF = footJacobians(r.model, data, q);
    Eigen::Vector3d force_sum = Eigen::Vector3d::Zero(), torque_sum = Eigen::Vector3d::Zero();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      EXPECT_LT((dyn.footPosition(s, leg) - data.p_WF[leg]).norm(), 1e-12);
      EXPECT_LT((dyn.footVelocity(s, u, leg) - J_WF[leg].topRows<3>() * v).norm(),
                1e-10 * (1 + v.norm()));
      const Eigen::Vector3d f_i = u.segment<3>(input_index::contactForce(leg));
      force_sum += f_i;
      torque_sum += (data.p_WF[leg] - p_WC).cross(f_i);
    }
    // Eq. 3 with the model's CoM and feet.
    EXPECT_LT((f.segment<3>(state_index::kComVelocity) -
               (force_sum / dyn.mass() + CentroidalDynamics::gravity()))
                  .norm(),
              1e-12);
    EXPECT_LT((f.segment<3>(state_index::kAngularMomentum) - torque_sum / dyn.mass()).norm(),
              1e-11);
  }
}

// SRBD: the frozen quantities are the rigid-body model's at the nominal joints with the base at
// the origin (as OCS2 computes them with ccrba), and its moment arms use the actual feet.
TEST(CentroidalDynamics, SingleRigidBodyUsesNominalMassPropertiesAndActualFeet) {
  const AnymalC& r = robot();
  CentroidalDynamics srbd(r.model, r.legs, CentroidalModelKind::kSingleRigidBody);
  RobotData data(r.model);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(18);
  q0.tail<kNumJoints>() = r.legs.default_joint_positions;
  centroidalMomentumMatrix(r.model, data, q0);
  EXPECT_LT((srbd.comNominalInBase() - data.com).norm(), 1e-12);
  EXPECT_LT((srbd.inertiaNominalInBase() - data.I_com).norm(), 1e-12);

  std::mt19937 rng(501);
  for (int trial = 0; trial < 50; ++trial) {
    const StateVector s = randomState(r.model, rng);
    const InputVector u = randomInput(rng);
    const Eigen::VectorXd q = configurationOf(s);
    const Eigen::Vector3d theta = s.segment<3>(state_index::kBaseOrientation);
    const Eigen::Matrix3d R = rotationMatrixZyx(theta);
    const Eigen::Vector3d p_WC =
        s.segment<3>(state_index::kBasePosition) + R * srbd.comNominalInBase();
    EXPECT_LT((srbd.comPosition(s) - p_WC).norm(), 1e-12);
    forwardKinematics(r.model, data, q);
    footPositions(r.model, data);
    Eigen::Vector3d torque_sum = Eigen::Vector3d::Zero();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      EXPECT_LT((srbd.footPosition(s, leg) - data.p_WF[leg]).norm(), 1e-12);
      torque_sum += (data.p_WF[leg] - p_WC).cross(u.segment<3>(input_index::contactForce(leg)));
    }
    const StateVector f = srbd.flowMap(s, u);
    EXPECT_LT((f.segment<3>(state_index::kAngularMomentum) - torque_sum / srbd.mass()).norm(),
              1e-11);
    // ω_W = R I⁰ Rᵀ⁻¹ L, v_WB = v_com − ω_W × R c⁰: the joint velocities play no role.
    const Eigen::Vector3d L = srbd.mass() * s.segment<3>(state_index::kAngularMomentum);
    const Eigen::Vector3d omega_W = R * srbd.inertiaNominalInBase().inverse() * R.transpose() * L;
    const Eigen::Matrix<double, 6, 1> twist = srbd.baseTwist(s, u);
    EXPECT_LT((twist.tail<3>() - omega_W).norm(), 1e-12);
    EXPECT_LT((twist.head<3>() - (s.segment<3>(state_index::kComVelocity) -
                                  omega_W.cross(R * srbd.comNominalInBase())))
                  .norm(),
              1e-12);
  }
}

// At q_j = q_j⁰ and v_j = 0 the frozen mass properties are the actual ones and A_j v_j = 0, so
// both models give the same f (any base pose, momentum and forces).
TEST(CentroidalDynamics, SingleRigidBodyEqualsFullAtNominalJointsAndRest) {
  const AnymalC& r = robot();
  CentroidalDynamics full(r.model, r.legs, CentroidalModelKind::kFullCentroidal);
  CentroidalDynamics srbd(r.model, r.legs, CentroidalModelKind::kSingleRigidBody);
  std::mt19937 rng(601);
  for (int trial = 0; trial < 50; ++trial) {
    StateVector s = randomState(r.model, rng);
    InputVector u = randomInput(rng);
    s.segment<kNumJoints>(state_index::kJointPositions) = r.legs.default_joint_positions;
    u.segment<kNumJoints>(input_index::kJointVelocities).setZero();
    const StateVector f_full = full.flowMap(s, u);
    EXPECT_LT((f_full - srbd.flowMap(s, u)).norm(), 1e-12 * (1 + f_full.norm()));
  }
  // And they do differ away from it (the test could fail).
  StateVector s = randomState(r.model, rng);
  const InputVector u = randomInput(rng);
  EXPECT_GT((full.flowMap(s, u) - srbd.flowMap(s, u)).norm(), 1e-3);
}

// Standing still on four feet. With f_i = m g / 4 the linear momentum is conserved, nothing
// moves, and the angular momentum changes by the gravity torque about the feet centroid:
// Σ (p_F − p_C) × (m g/4) e_z / m = g (p̄_F − p_C) × e_z — zero only if the CoM is above the
// centroid of the feet. Redistributing the vertical forces to the statically balancing ones
// makes the whole of f vanish.
TEST(CentroidalDynamics, StandingEquilibrium) {
  const AnymalC& r = robot();
  RobotData data(r.model);
  const Eigen::VectorXd q = neutralConfiguration(r.model, r.legs);
  StateVector s = StateVector::Zero();
  s.segment<3>(state_index::kBasePosition) = q.head<3>();
  s.segment<kNumJoints>(state_index::kJointPositions) = r.legs.default_joint_positions;
  const double g = 9.81;
  const Eigen::Vector3d p_WC = centerOfMass(r.model, data, q);
  footPositions(r.model, data);
  Eigen::Vector3d feet_centroid = Eigen::Vector3d::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) feet_centroid += data.p_WF[leg] / kNumLegs;
  const Eigen::Vector3d expected_torque_rate =
      g * (feet_centroid - p_WC).cross(Eigen::Vector3d::UnitZ());

  for (CentroidalModelKind kind : kKinds) {
    SCOPED_TRACE(to_string(kind));
    CentroidalDynamics dyn(r.model, r.legs, kind);
    const double m = dyn.mass();
    InputVector u = InputVector::Zero();
    for (int leg = 0; leg < kNumLegs; ++leg) u(input_index::contactForce(leg) + 2) = m * g / 4;
    const StateVector f = dyn.flowMap(s, u);
    EXPECT_LT(f.segment<3>(state_index::kComVelocity).norm(), 1e-12);
    EXPECT_LT((f.segment<3>(state_index::kAngularMomentum) - expected_torque_rate).norm(), 1e-12);
    EXPECT_LT(f.tail<18>().norm(), 1e-12);  // base and joints at rest

    // Vertical forces that balance gravity and its torque (minimum norm of 3 equations in 4
    // unknowns: Σ f_z = m g, Σ (p_F − p_C) × f_z e_z = 0).
    Eigen::Matrix<double, 3, 4> A;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Eigen::Vector3d d = data.p_WF[leg] - p_WC;
      A.col(leg) << 1.0, d.y(), -d.x();
    }
    const Eigen::Vector4d fz =
        A.transpose() * (A * A.transpose()).ldlt().solve(Eigen::Vector3d(m * g, 0.0, 0.0));
    for (int leg = 0; leg < kNumLegs; ++leg) u(input_index::contactForce(leg) + 2) = fz(leg);
    EXPECT_LT(dyn.flowMap(s, u).norm(), 1e-12);
  }
  RecordProperty("standing_torque_rate_mg4",
                 std::to_string(expected_torque_rate.x()) + " " +
                     std::to_string(expected_torque_rate.y()));
}

TEST(CentroidalDynamics, EvaluationAllocatesNothing) {
  const AnymalC& r = robot();
  std::mt19937 rng(701);
  for (CentroidalModelKind kind : kKinds) {
    CentroidalDynamics dyn(r.model, r.legs, kind);
    StateVector f;
    StateMatrix dfds;
    StateInputMatrix dfdu;
    Eigen::Vector3d v_WF;
    Matrix3xState dv_ds;
    Matrix3xInput dv_du;
    std::vector<StateVector> states;
    std::vector<InputVector> inputs;
    for (int i = 0; i < 10; ++i) {
      states.push_back(randomState(r.model, rng));
      inputs.push_back(randomInput(rng));
    }
    double sink = 0.0;
    testing::AllocationCounter counter;
    for (int i = 0; i < 10; ++i) {
      sink += dyn.flowMap(states[i], inputs[i]).sum();
      dyn.linearize(states[(i + 1) % 10], inputs[i], f, dfds, dfdu);
      for (int leg = 0; leg < kNumLegs; ++leg) {
        dyn.footVelocityLinearization(states[i], inputs[i], leg, v_WF, dv_ds, dv_du);
        dyn.footPositionJacobian(states[i], leg, dv_ds);
        sink += dyn.footPosition(states[i], leg).sum() +
                dyn.footVelocity(states[i], inputs[i], leg).sum();
      }
      sink += dyn.comPosition(states[i]).sum() + dyn.baseTwist(states[i], inputs[i]).sum();
    }
    EXPECT_EQ(counter.count(), 0) << to_string(kind);
    EXPECT_TRUE(std::isfinite(sink));
  }
}

/// Runs @p fn and returns the std::invalid_argument message ("" if nothing was thrown).
std::string invalidArgumentMessage(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CentroidalDynamics, WrongSizesThrowWithExpectedAndGot) {
  const AnymalC& r = robot();
  CentroidalDynamics dyn(r.model, r.legs, CentroidalModelKind::kFullCentroidal);
  const Eigen::VectorXd s = StateVector::Zero(), u = InputVector::Zero();
  const Eigen::VectorXd short_s = Eigen::VectorXd::Zero(23), long_u = Eigen::VectorXd::Zero(25);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(24);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(24, 24), B = Eigen::MatrixXd::Zero(24, 24);
  Eigen::MatrixXd A_bad = Eigen::MatrixXd::Zero(24, 23);
  EXPECT_NE(invalidArgumentMessage([&] { dyn.flowMap(short_s, u); })
                .find("s has size 23, expected 24"),
            std::string::npos);
  EXPECT_NE(invalidArgumentMessage([&] { dyn.flowMap(s, long_u); })
                .find("u has size 25, expected 24"),
            std::string::npos);
  EXPECT_NE(invalidArgumentMessage([&] { dyn.linearize(s, u, f, A_bad, B); })
                .find("dfds has shape 24x23, expected 24x24"),
            std::string::npos);
  Eigen::VectorXd f_bad = Eigen::VectorXd::Zero(12);
  EXPECT_NE(invalidArgumentMessage([&] { dyn.linearize(s, u, f_bad, A, B); })
                .find("f has size 12, expected 24"),
            std::string::npos);
  EXPECT_NO_THROW(dyn.linearize(s, u, f, A, B));  // dynamic storage of the right size is fine
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, 24), J_bad = Eigen::MatrixXd::Zero(3, 18);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(3);
  EXPECT_NE(invalidArgumentMessage([&] { dyn.footPositionJacobian(s, 0, J_bad); })
                .find("dp_ds has shape 3x18, expected 3x24"),
            std::string::npos);
  EXPECT_NE(invalidArgumentMessage([&] { dyn.footVelocityLinearization(s, u, 4, v, J, J); })
                .find("leg index 4 out of range"),
            std::string::npos);
  EXPECT_NE(invalidArgumentMessage([&] { dyn.footPosition(short_s, 0); })
                .find("s has size 23, expected 24"),
            std::string::npos);
  EXPECT_NE(invalidArgumentMessage([&] {
              centroidalModelParameters(r.model, Eigen::VectorXd::Zero(11));
            }).find("q_joints_nominal has size 11, expected 12"),
            std::string::npos);
  EXPECT_THROW(centroidalModelKindFromString("srbd"), std::invalid_argument);
  EXPECT_EQ(centroidalModelKindFromString("single_rigid_body"),
            CentroidalModelKind::kSingleRigidBody);
  EXPECT_EQ(centroidalModelKindFromString(to_string(CentroidalModelKind::kFullCentroidal)),
            CentroidalModelKind::kFullCentroidal);
}

}  // namespace
}  // namespace legged_nmpc
