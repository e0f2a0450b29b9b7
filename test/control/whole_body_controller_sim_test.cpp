// Physics outcomes of WholeBodyController in MuJoCo (urdf/scene.xml, 1 kHz, ground-truth state):
// the stance sign (ERRATA 8) through measured ground reaction forces, standing on a constant
// plan, swing-leg tracking on three legs, and the safe mode. Deterministic (no noise, seeded).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "control/wbc_test_utils.h"
#include "legged_nmpc/control/whole_body_controller.h"
#include "legged_nmpc/sim/mujoco_sim.h"

namespace legged_nmpc {
namespace {

using testing::anymalLegFrames;
using testing::anymalRobotModel;
using testing::constantPolicy;
using testing::repoPath;
using testing::standingInput;
using testing::standingState;

constexpr double kInf = std::numeric_limits<double>::infinity();

ContactFlags measuredContacts(const MujocoSim& sim) {
  return ContactFlags(sim.contacts().foot_in_contact);
}

// Shipped settings; hand-made plans are not refreshed at 100 Hz, so no age limit.
WbcSettings testSettings() {
  WbcSettings s = testing::shippedWbcSettings();
  s.max_policy_age = kInf;
  return s;
}

// The robot as the tests see it: simulator + controller in a loop on the ground truth.
class ClosedLoop {
 public:
  explicit ClosedLoop(const WbcSettings& settings)
      : sim_(repoPath("urdf/scene.xml"), SimSettings{}),
        wbc_(anymalRobotModel(), anymalLegFrames(), settings),
        q_(18),
        v_(18) {
    sim_.resetStanding(anymalLegFrames().default_joint_positions);
  }

  /// One 1 ms step with the policy; returns the controller status.
  WbcStatus step(const Policy& policy) {
    q_ = sim_.state().q;
    v_ = sim_.state().v;
    const WbcStatus status =
        wbc_.compute(policy, sim_.time(), q_, v_, measuredContacts(sim_), &tau_);
    EXPECT_EQ(sim_.step(tau_), SimStatus::kOk);
    max_non_foot_contacts_ = std::max(max_non_foot_contacts_, sim_.contacts().non_foot_contacts);
    min_base_height_ = std::min(min_base_height_, sim_.base().p_WB.z());
    return status;
  }

  MujocoSim& sim() { return sim_; }
  WholeBodyController& wbc() { return wbc_; }
  const JointTorques& tau() const { return tau_; }
  int maxNonFootContacts() const { return max_non_foot_contacts_; }
  double minBaseHeight() const { return min_base_height_; }

 private:
  MujocoSim sim_;
  WholeBodyController wbc_;
  Eigen::VectorXd q_, v_;
  JointTorques tau_ = JointTorques::Zero();
  int max_non_foot_contacts_ = 0;
  double min_base_height_ = kInf;
};

// Standing plan at the simulator's initial pose: m·g / 4 per foot, zero gains, all in stance.
Policy standingPolicy(const MujocoSim& sim, double t0, double t1) {
  const double m = anymalRobotModel().totalMass();
  return constantPolicy(
      standingState(sim.state().q.head<3>(), anymalLegFrames().default_joint_positions),
      standingInput(m, ContactFlags::stance()), ContactFlags::stance(), t0, t1);
}

TEST(WholeBodyControllerSim, StandsFiveSecondsOnAConstantStandingPlan) {
  ClosedLoop loop(testSettings());
  const Eigen::Vector3d p0 = loop.sim().base().p_WB;
  const Policy policy = standingPolicy(loop.sim(), 0.0, 6.0);
  const double mg4 = anymalRobotModel().totalMass() * kGravity / 4.0;
  std::array<Eigen::Vector3d, 4> f_mean{};
  for (auto& f : f_mean) f.setZero();
  int samples = 0;
  double max_height_error = 0.0, max_drift = 0.0;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_EQ(loop.step(policy), WbcStatus::kOk);
    const Eigen::Vector3d p = loop.sim().base().p_WB;
    max_height_error = std::max(max_height_error, std::abs(p.z() - p0.z()));
    max_drift = std::max(max_drift, (p - p0).head<2>().norm());
    if (k >= 4000) {
      for (int leg = 0; leg < 4; ++leg) f_mean[leg] += loop.sim().contacts().f_W[leg];
      ++samples;
    }
  }
  std::printf("standing 5 s: max |dz| %.4f m, max drift %.4f m, saturation %.4f\n",
              max_height_error, max_drift, loop.wbc().info().saturationFraction());
  EXPECT_EQ(loop.maxNonFootContacts(), 0);
  EXPECT_LT(max_height_error, 0.02);
  EXPECT_LT(max_drift, 0.01);
  for (int leg = 0; leg < 4; ++leg) {
    f_mean[leg] /= samples;
    std::printf("  %s: measured f = (%.2f, %.2f, %.2f) N, planned (0, 0, %.2f)\n",
                kLegNames[leg], f_mean[leg].x(), f_mean[leg].y(), f_mean[leg].z(), mg4);
    EXPECT_NEAR(f_mean[leg].z(), mg4, 0.1 * mg4) << kLegNames[leg];
    EXPECT_LT(f_mean[leg].head<2>().norm(), 0.1 * mg4) << kLegNames[leg];
  }
}

TEST(WholeBodyControllerSim, PlannedSqueezeComesOutAsMeasuredSqueeze) {
  // ERRATA 8 in physics: internal forces (zero net wrench) that pull each front/hind foot
  // towards its partner. With τ = −Jᵀ f the ground must push each foot inwards; with the
  // wrong sign it would push outwards. Quasi-static, so the measured forces are the planned.
  ClosedLoop loop(testSettings());
  const Policy standing = standingPolicy(loop.sim(), 0.0, 3.0);
  Policy policy = standing;
  const std::array<Eigen::Vector3d, 4> p_WF = loop.sim().footPositions();
  const double squeeze = 40.0;  // N, well inside the friction cone of ~130 N normal force
  std::array<Eigen::Vector3d, 4> f_squeeze;
  for (int leg = 0; leg < 4; ++leg) {
    const int partner = leg ^ 1;  // LF<->RF, LH<->RH
    Eigen::Vector3d d = p_WF[partner] - p_WF[leg];
    d.z() = 0.0;
    f_squeeze[leg] = squeeze * d.normalized();
  }
  for (InputVector& u : policy.inputs) {
    for (int leg = 0; leg < 4; ++leg) u.segment<3>(3 * leg) += f_squeeze[leg];
  }
  std::array<Eigen::Vector3d, 4> f_mean{};
  for (auto& f : f_mean) f.setZero();
  int samples = 0;
  for (int k = 0; k < 2500; ++k) {
    ASSERT_EQ(loop.step(k < 500 ? standing : policy), WbcStatus::kOk);
    if (k >= 2000) {
      for (int leg = 0; leg < 4; ++leg) f_mean[leg] += loop.sim().contacts().f_W[leg];
      ++samples;
    }
  }
  EXPECT_EQ(loop.maxNonFootContacts(), 0);
  for (int leg = 0; leg < 4; ++leg) {
    f_mean[leg] /= samples;
    const Eigen::Vector3d planned = policy.inputs[0].segment<3>(3 * leg);
    std::printf("  %s: measured f = (%.2f, %.2f, %.2f) N, planned (%.2f, %.2f, %.2f)\n",
                kLegNames[leg], f_mean[leg].x(), f_mean[leg].y(), f_mean[leg].z(), planned.x(),
                planned.y(), planned.z());
    // The squeeze component: the right sign and within 15 % of its size.
    const double along = f_mean[leg].dot(f_squeeze[leg].normalized());
    EXPECT_NEAR(along, squeeze, 0.15 * squeeze) << kLegNames[leg];
  }
}

// Joint positions of all legs that put the base at p_WB (level) with the feet at p_WF (world):
// Newton on the foot positions with the 3x3 leg Jacobians.
Eigen::VectorXd legInverseKinematics(const Eigen::Vector3d& p_WB,
                                     const std::array<Eigen::Vector3d, 4>& p_WF,
                                     const Eigen::VectorXd& q_j_guess) {
  const RobotModel& model = anymalRobotModel();
  RobotData data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(18);
  q.head<3>() = p_WB;
  q.tail<12>() = q_j_guess;
  for (int it = 0; it < 20; ++it) {
    footJacobians(model, data, q);
    for (int leg = 0; leg < 4; ++leg) {
      const Eigen::Vector3d e = p_WF[leg] - data.p_WF[leg];
      q.segment<3>(6 + 3 * leg) += legJacobian(data, leg).inverse() * e;
    }
  }
  footJacobians(model, data, q);
  for (int leg = 0; leg < 4; ++leg) EXPECT_LT((p_WF[leg] - data.p_WF[leg]).norm(), 1e-9);
  return q.tail<12>();
}

double smoothStep(double a) {
  a = std::clamp(a, 0.0, 1.0);
  return a * a * (3.0 - 2.0 * a);
}

// A dynamically consistent three-legged plan, made by hand as an MPC would: 0–1 s shift the base
// away from LF, 1–1.5 s unload LF, from 1.5 s swing LF on a joint-space sinusoid (1 Hz, from
// and back to its stance posture). Joints by inverse kinematics (stance feet fixed); forces
// from the centroidal dynamics of that motion, ḣ = Σ f − m g e_z and L̇ = Σ (p_i − c) × f_i
// (finite differences of h = A(q) q̇), distributed over the stance feet by weighted minimum norm.
struct SwingPlan {
  Eigen::Vector3d p0, shift;
  std::array<Eigen::Vector3d, 4> p_WF;
  Eigen::Vector3d swing_amplitude;  // LF HAA, HFE, KFE (rad)
  double frequency = 1.0;
  double t_shift = 1.0, t_unload = 1.5, t_swing = 1.5;

  Eigen::Vector3d basePosition(double t) const { return p0 + smoothStep(t / t_shift) * shift; }

  // Planned joint offset of LF from its stance posture (rad).
  Eigen::Vector3d swingOffset(double t) const {
    if (t < t_swing) return Eigen::Vector3d::Zero();
    return swing_amplitude * 0.5 * (1.0 - std::cos(2.0 * M_PI * frequency * (t - t_swing)));
  }

  Eigen::VectorXd configuration(double t) const {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(18);
    q.head<3>() = basePosition(t);
    q.tail<12>() =
        legInverseKinematics(q.head<3>(), p_WF, anymalLegFrames().default_joint_positions);
    q.segment<3>(6) += swingOffset(t);
    return q;
  }

  // Centroidal momentum h = A(q) q̇ (6) of the planned motion at t (q̇ by central differences).
  Eigen::Matrix<double, 6, 1> momentum(double t, RobotData* data) const {
    constexpr double h = 1e-3;
    const Eigen::VectorXd v = (configuration(t + h) - configuration(t - h)) / (2.0 * h);
    return centroidalMomentum(anymalRobotModel(), *data, configuration(t), v);
  }

  ContactFlags contacts(double t) const {
    return t < t_swing ? ContactFlags::stance() : ContactFlags::parse("RF_LH_RH");
  }

  // The weighted pseudo-inverse (12x6) that distributes a wrench [force; moment about the CoM]
  // over the stance feet at t: horizontal forces cost 10x vertical ones, and LF's cost rises
  // as it is unloaded over [t_shift, t_unload].
  Eigen::Matrix<double, 12, 6> wrenchDistribution(double t, const Eigen::Vector3d& p_com) const {
    const ContactFlags c = contacts(t);
    const double lf_weight = 1.0 - smoothStep((t - t_shift) / (t_unload - t_shift));
    Eigen::Matrix<double, 6, 12> G = Eigen::Matrix<double, 6, 12>::Zero();
    Eigen::Matrix<double, 12, 1> w_inv = Eigen::Matrix<double, 12, 1>::Zero();
    for (int leg = 0; leg < 4; ++leg) {
      if (!c.inContact(leg)) continue;
      G.block<3, 3>(0, 3 * leg).setIdentity();
      G.block<3, 3>(3, 3 * leg) = skew(Eigen::Vector3d(p_WF[leg] - p_com));
      const double scale = leg == 0 ? std::max(lf_weight, 1e-6) : 1.0;
      w_inv.segment<3>(3 * leg) = scale * Eigen::Vector3d(0.1, 0.1, 1.0);
    }
    const Eigen::Matrix<double, 12, 12> W_inv = w_inv.asDiagonal();
    return W_inv * G.transpose() * (G * W_inv * G.transpose()).inverse();
  }

  void operator()(double t, StateVector* s, InputVector* u, ContactFlags* c) const {
    const RobotModel& model = anymalRobotModel();
    const double m = model.totalMass();
    RobotData data(model);
    constexpr double h = 1e-3;
    const Eigen::VectorXd q = configuration(t);
    const Eigen::VectorXd v = (configuration(t + h) - configuration(t - h)) / (2.0 * h);
    const Eigen::Matrix<double, 6, 1> h_dot =
        (momentum(t + h, &data) - momentum(t - h, &data)) / (2.0 * h);
    const Eigen::Matrix<double, 6, 1> h_now = centroidalMomentum(model, data, q, v);
    const Eigen::Vector3d p_com = data.com;
    *c = contacts(t);
    Eigen::Matrix<double, 6, 1> b;  // the net wrench the feet must supply
    b.head<3>() = h_dot.head<3>() + Eigen::Vector3d(0.0, 0.0, m * kGravity);
    b.tail<3>() = h_dot.tail<3>();
    *s = standingState(q.head<3>(), q.tail<12>());
    s->segment<3>(state_index::kComVelocity) = h_now.head<3>() / m;
    s->segment<3>(state_index::kAngularMomentum) = h_now.tail<3>() / m;
    u->head<12>() = wrenchDistribution(t, p_com) * b;
    u->tail<12>() = v.tail<12>();
  }

  // Hand-made MPC-like feedback: a 2 Hz, ζ = 0.7 PD on the base position/velocity and on the
  // base attitude/angular momentum, as a corrective wrench distributed like the plan's forces.
  // Three-legged stance on compliant stance legs is an inverted pendulum; without feedback on
  // the state (which the MPC gives by replanning, or by these gains) it tips over.
  FeedbackGain gain(double t) const {
    const RobotModel& model = anymalRobotModel();
    const double m = model.totalMass();
    RobotData data(model);
    const Eigen::Vector3d p_com = centerOfMass(model, data, configuration(t));
    const double omega = 2.0 * M_PI * 2.0, zeta = 0.7, inertia = 3.0;  // kg m², rough
    Eigen::Matrix<double, 6, kStateDim> W = Eigen::Matrix<double, 6, kStateDim>::Zero();
    for (int i = 0; i < 3; ++i) {
      W(i, state_index::kBasePosition + i) = -m * omega * omega;
      W(i, state_index::kComVelocity + i) = -m * 2.0 * zeta * omega;
      W(3 + i, state_index::kAngularMomentum + i) = -m * 2.0 * zeta * omega;  // ΔL = m Δ(L/m)
      // Small attitude error about world x, y, z = Δ(roll, pitch, yaw) = θ entries 2, 1, 0.
      W(3 + i, state_index::kBaseOrientation + 2 - i) = -inertia * omega * omega;
    }
    FeedbackGain K = FeedbackGain::Zero();
    K.topRows<12>() = wrenchDistribution(t, p_com) * W;
    return K;
  }
};

SwingPlan makeSwingPlan(const MujocoSim& sim) {
  SwingPlan plan;
  plan.p0 = sim.base().p_WB;
  plan.shift = Eigen::Vector3d(-0.06, -0.05, 0.0);  // towards RH: CoM well inside RF-LH-RH
  // Foot frames (not the sphere bottoms) from the model at the initial pose.
  const RobotModel& model = anymalRobotModel();
  RobotData data(model);
  Eigen::VectorXd q = sim.state().q;
  footJacobians(model, data, q);
  for (int leg = 0; leg < 4; ++leg) plan.p_WF[leg] = data.p_WF[leg];
  plan.swing_amplitude = Eigen::Vector3d(0.0, 0.5, -1.0);  // flex hip and knee: foot up
  return plan;
}

// Settings for the plans with feedback gains.
WbcSettings feedbackSettings() {
  WbcSettings s = testSettings();
  s.use_feedback_gains = true;
  return s;
}

struct SwingOutcome {
  double rms = 0.0, max_error = 0.0, max_foot_rise = 0.0, max_tilt = 0.0, max_base_error = 0.0;
  int lf_contacts_mid_swing = 0, non_foot_contacts = 0;
};

// Runs the three-legged swing plan (three 1 Hz cycles) and measures LF's joint tracking from
// half a second into the swing on.
SwingOutcome runSwing(const WbcSettings& settings) {
  ClosedLoop loop(settings);
  const SwingPlan plan = makeSwingPlan(loop.sim());
  const double t_end = plan.t_swing + 3.0;
  Policy policy = testing::policyFromFunction(0.0, t_end, 450, plan);  // 10 ms nodes
  for (int k = 0; k < policy.horizon(); ++k) policy.gains[k] = plan.gain(policy.times[k]);
  PolicySample sample;
  SwingOutcome out;
  double sum_sq = 0.0;
  int n = 0;
  const double foot_z0 = loop.sim().footPositions()[0].z();
  for (int k = 0; k < static_cast<int>(t_end * 1000); ++k) {
    EXPECT_EQ(loop.step(policy), WbcStatus::kOk);
    const double t = loop.sim().time();
    const Eigen::Vector3d theta = loop.sim().base().theta_WB;
    out.max_tilt = std::max({out.max_tilt, std::abs(theta.y()), std::abs(theta.z())});
    out.max_base_error =
        std::max(out.max_base_error, (loop.sim().base().p_WB - plan.basePosition(t)).norm());
    if (t > plan.t_swing + 0.5) {
      policy.evaluate(t, &sample);
      const Eigen::Vector3d e = sample.x.segment<3>(state_index::jointPositions(0)) -
                                loop.sim().jointPositions().head<3>();
      sum_sq += e.squaredNorm() / 3.0;
      out.max_error = std::max(out.max_error, e.cwiseAbs().maxCoeff());
      ++n;
      out.max_foot_rise = std::max(out.max_foot_rise, loop.sim().footPositions()[0].z() - foot_z0);
      const double phase = std::fmod(t - plan.t_swing, 1.0 / plan.frequency) * plan.frequency;
      if (phase > 0.2 && phase < 0.8 && loop.sim().contacts().foot_in_contact[0]) {
        ++out.lf_contacts_mid_swing;
      }
    }
  }
  out.rms = std::sqrt(sum_sq / n);
  out.non_foot_contacts = loop.maxNonFootContacts();
  std::printf("swing LF (acceleration feed-forward %s): joint RMS error %.4f rad, max %.4f rad, "
              "foot rise %.3f m; base error max %.4f m, max |pitch|,|roll| %.4f rad\n",
              settings.swing_acceleration_feedforward ? "on" : "off", out.rms, out.max_error,
              out.max_foot_rise, out.max_base_error, out.max_tilt);
  return out;
}

TEST(WholeBodyControllerSim, SwingLegTracksASinusoidWhileThreeLegsHoldTheRobot) {
  const SwingOutcome out = runSwing(feedbackSettings());
  EXPECT_GT(out.max_foot_rise, 0.1);  // the swing is a real one
  EXPECT_LT(out.rms, 0.005);
  EXPECT_LT(out.max_error, 0.01);
  EXPECT_EQ(out.lf_contacts_mid_swing, 0);
  EXPECT_EQ(out.non_foot_contacts, 0);
  EXPECT_LT(out.max_base_error, 0.01);
  EXPECT_LT(out.max_tilt, 0.02);

  // The acceleration feed-forward is what makes the swing PD's job small.
  WbcSettings pd_only = feedbackSettings();
  pd_only.swing_acceleration_feedforward = false;
  const SwingOutcome without = runSwing(pd_only);
  EXPECT_LT(out.rms, 0.5 * without.rms);
}

TEST(WholeBodyControllerSim, StalePolicyGivesSafeModeAndTheRobotKeepsStanding) {
  ClosedLoop loop(testing::shippedWbcSettings());  // max_policy_age 0.25 s, validity 0.05 s
  const Eigen::Vector3d p0 = loop.sim().base().p_WB;
  const Policy policy = standingPolicy(loop.sim(), 0.0, 0.2);  // never refreshed
  int stale = 0;
  double max_height_error = 0.0, max_drift = 0.0;
  for (int k = 0; k < 3500; ++k) {
    const double t = loop.sim().time();
    const WbcStatus status = loop.step(policy);
    if (t <= 0.2) {
      ASSERT_EQ(status, WbcStatus::kOk) << "t = " << t;
    } else if (t > 0.251) {
      ASSERT_EQ(status, WbcStatus::kPolicyStale) << "t = " << t;
      ++stale;
    }
    const Eigen::Vector3d p = loop.sim().base().p_WB;
    max_height_error = std::max(max_height_error, std::abs(p.z() - p0.z()));
    max_drift = std::max(max_drift, (p - p0).head<2>().norm());
  }
  std::printf("stale policy, 3.5 s: %d safe-mode steps, max |dz| %.4f m, drift %.4f m\n", stale,
              max_height_error, max_drift);
  EXPECT_GE(stale, 3000);
  EXPECT_TRUE(loop.wbc().inSafeMode());
  EXPECT_EQ(loop.maxNonFootContacts(), 0);
  EXPECT_LT(max_height_error, 0.02);
  EXPECT_LT(max_drift, 0.01);
}

TEST(WholeBodyControllerSim, SafeModeDuringASwingPutsTheFootDownAndStands) {
  // The MPC stops updating while LF is in the air: the safe mode blends to the default
  // posture, the foot comes down, and the robot stands on four feet.
  ClosedLoop loop(feedbackSettings());
  const SwingPlan plan = makeSwingPlan(loop.sim());
  Policy policy = testing::policyFromFunction(0.0, 2.0, 200, plan);  // ends mid-swing
  for (int k = 0; k < policy.horizon(); ++k) policy.gains[k] = plan.gain(policy.times[k]);
  for (int k = 0; k < 5000; ++k) {
    const double t = loop.sim().time();
    const WbcStatus status = loop.step(policy);
    if (t < 2.0) {
      ASSERT_EQ(status, WbcStatus::kOk) << "t = " << t;
    }
    if (t > 2.06) {
      ASSERT_EQ(status, WbcStatus::kPolicyStale) << "t = " << t;
    }
  }
  const std::array<bool, 4> contact = loop.sim().contacts().foot_in_contact;
  std::printf("safe mode from a swing: min base height %.3f m, final %.3f m, contacts %d%d%d%d\n",
              loop.minBaseHeight(), loop.sim().base().p_WB.z(), contact[0], contact[1],
              contact[2], contact[3]);
  EXPECT_EQ(loop.maxNonFootContacts(), 0);
  EXPECT_GT(loop.minBaseHeight(), 0.45);
  for (int leg = 0; leg < 4; ++leg) EXPECT_TRUE(contact[leg]) << kLegNames[leg];
  EXPECT_LT(std::abs(loop.sim().base().theta_WB.y()), 0.05);
  EXPECT_LT(std::abs(loop.sim().base().theta_WB.z()), 0.05);
}

}  // namespace
}  // namespace legged_nmpc
