#pragma once
/// @file model_test_utils.h
/// Shared by the test/model/ suites: the ANYmal C model, seeded random states, and MuJoCo 2.2
/// as the oracle (urdf/anymal_c.xml with contacts, constraints and passive forces disabled).
///
/// MuJoCo's free joint: qpos = [p (3), quat wxyz (4)], qvel = [linear (3, world), angular (3,
/// LOCAL base frame)]. Ours: v = [v_WB (world), omega_WB (world), v_j]. So
/// qvel = T v with T = blkdiag(1, R_WB^T, P) (P: our joint order -> MuJoCo dof order), and
/// qacc = T a exactly (d/dt (R^T w) = R^T dw/dt since w_B x w_B = 0). Hence
/// M = T^T M_mj T, b = T^T b_mj, tau = T^T tau_mj, J = J_mj T.

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "legged_nmpc/model/model.h"

namespace legged_nmpc::testing {

inline std::string sourcePath(const std::string& relative) {
  return std::string(LEGGED_NMPC_SOURCE_DIR) + "/" + relative;
}

inline const LegFrames& anymalLegs() {
  static const LegFrames legs = loadLegFrames(sourcePath("config/anymal_c/robot.yaml"));
  return legs;
}

inline const RobotModel& anymalModel() {
  static const RobotModel model = loadRobotModel(sourcePath("urdf/anymal_c.urdf"), anymalLegs());
  return model;
}

/// Random base pose (|p| <= 1 m, any yaw, |pitch|, |roll| <= 1.2 rad) and joints within their
/// limits (continuous joints in [-pi, pi]).
inline Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), u01(0.0, 1.0);
  Eigen::VectorXd q(model.nq());
  for (int i = 0; i < 3; ++i) q(i) = unit(rng);
  q(3) = M_PI * unit(rng);
  q(4) = 1.2 * unit(rng);
  q(5) = 1.2 * unit(rng);
  for (int j = 0; j < model.nj(); ++j) {
    const double lo = std::max(model.jointPositionLower()(j), -M_PI);
    const double hi = std::min(model.jointPositionUpper()(j), M_PI);
    q(6 + j) = lo + (hi - lo) * u01(rng);
  }
  return q;
}

/// Standard normal entries, scaled by @p scale.
inline Eigen::VectorXd randomVector(int n, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = scale * normal(rng);
  return x;
}

inline double relativeError(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected) {
  return (actual - expected).norm() / std::max(1.0, expected.norm());
}

/// MuJoCo model + data for the oracle comparisons.
class MujocoOracle {
 public:
  MujocoOracle(const std::string& mjcf_path, const RobotModel& model) : nv_(model.nv()) {
    char error[1000] = "";
    m_ = mj_loadXML(mjcf_path.c_str(), nullptr, error, sizeof(error));
    if (m_ == nullptr) throw std::runtime_error("MuJoCo cannot load " + mjcf_path + ": " + error);
    // Rigid-body dynamics only: no contacts, no joint-limit constraints, no passive forces.
    m_->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_CONSTRAINT | mjDSBL_PASSIVE;
    d_ = mj_makeData(m_);
    if (m_->nv != model.nv()) throw std::runtime_error("MuJoCo nv differs from the model's");
    const int free = mj_name2id(m_, mjOBJ_JOINT, "base_free");
    if (free < 0 || m_->jnt_type[free] != mjJNT_FREE) throw std::runtime_error("no base_free");
    free_qpos_ = m_->jnt_qposadr[free];
    free_dof_ = m_->jnt_dofadr[free];
    for (const std::string& name : model.jointNames()) {
      const int id = mj_name2id(m_, mjOBJ_JOINT, name.c_str());
      if (id < 0) throw std::runtime_error("MuJoCo model has no joint " + name);
      joint_qpos_.push_back(m_->jnt_qposadr[id]);
      joint_dof_.push_back(m_->jnt_dofadr[id]);
    }
    base_body_ = mj_name2id(m_, mjOBJ_BODY, "base");
    if (base_body_ < 0) throw std::runtime_error("MuJoCo model has no body 'base'");
  }
  ~MujocoOracle() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  MujocoOracle(const MujocoOracle&) = delete;
  MujocoOracle& operator=(const MujocoOracle&) = delete;

  const mjModel* m() const { return m_; }
  mjData* d() const { return d_; }
  int baseBody() const { return base_body_; }

  /// T (nv x nv): MuJoCo qvel = T v for our v at configuration q.
  Eigen::MatrixXd velocityMap(const Eigen::VectorXd& q) const {
    const Eigen::Matrix3d R = rotationMatrixZyx<double>(q.segment<3>(3));
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(nv_, nv_);
    T.block<3, 3>(free_dof_, 0).setIdentity();
    T.block<3, 3>(free_dof_ + 3, 3) = R.transpose();
    for (std::size_t j = 0; j < joint_dof_.size(); ++j) T(joint_dof_[j], 6 + j) = 1.0;
    return T;
  }

  /// Sets qpos, qvel from our q, v, runs mj_forward (+ mj_subtreeVel), then sets qacc = T a.
  void set(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a) {
    const Eigen::Matrix3d R = rotationMatrixZyx<double>(q.segment<3>(3));
    const Eigen::Quaterniond quat(R);
    for (int i = 0; i < 3; ++i) d_->qpos[free_qpos_ + i] = q(i);
    d_->qpos[free_qpos_ + 3] = quat.w();
    d_->qpos[free_qpos_ + 4] = quat.x();
    d_->qpos[free_qpos_ + 5] = quat.y();
    d_->qpos[free_qpos_ + 6] = quat.z();
    for (std::size_t j = 0; j < joint_qpos_.size(); ++j) d_->qpos[joint_qpos_[j]] = q(6 + j);
    const Eigen::MatrixXd T = velocityMap(q);
    Eigen::Map<Eigen::VectorXd>(d_->qvel, nv_) = T * v;
    mj_forward(m_, d_);
    mj_subtreeVel(m_, d_);
    // mj_forward overwrites qacc with the forward-dynamics result: set ours afterwards.
    Eigen::Map<Eigen::VectorXd>(d_->qacc, nv_) = T * a;
  }

  /// Dense mass matrix in MuJoCo coordinates (after set()).
  Eigen::MatrixXd massMatrix() const {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(nv_, nv_);
    mj_fullM(m_, M.data(), d_->qM);
    return M;
  }
  Eigen::VectorXd bias() const { return Eigen::Map<const Eigen::VectorXd>(d_->qfrc_bias, nv_); }
  /// qfrc_inverse for the qacc of the last set().
  Eigen::VectorXd inverseDynamics() const {
    mj_inverse(m_, d_);
    return Eigen::Map<const Eigen::VectorXd>(d_->qfrc_inverse, nv_);
  }
  /// [jacp; jacr] (6 x nv, MuJoCo coordinates) of the site @p name.
  Eigen::MatrixXd siteJacobian(const std::string& name) const {
    const int site = mj_name2id(m_, mjOBJ_SITE, name.c_str());
    if (site < 0) throw std::runtime_error("MuJoCo model has no site " + name);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jp(3, nv_), jr(3, nv_);
    mj_jacSite(m_, d_, jp.data(), jr.data(), site);
    Eigen::MatrixXd J(6, nv_);
    J << jp, jr;
    return J;
  }
  Eigen::Vector3d sitePosition(const std::string& name) const {
    const int site = mj_name2id(m_, mjOBJ_SITE, name.c_str());
    if (site < 0) throw std::runtime_error("MuJoCo model has no site " + name);
    return Eigen::Map<const Eigen::Vector3d>(d_->site_xpos + 3 * site);
  }
  double totalMass() const { return m_->body_subtreemass[base_body_]; }
  Eigen::Vector3d subtreeCom() const {
    return Eigen::Map<const Eigen::Vector3d>(d_->subtree_com + 3 * base_body_);
  }
  /// [m v_com; L about the CoM] (world) of the whole robot.
  Eigen::Matrix<double, 6, 1> centroidalMomentum() const {
    Eigen::Matrix<double, 6, 1> h;
    const Eigen::Map<const Eigen::Vector3d> v_com(d_->subtree_linvel + 3 * base_body_);
    h.head<3>() = totalMass() * v_com;
    h.tail<3>() = Eigen::Map<const Eigen::Vector3d>(d_->subtree_angmom + 3 * base_body_);
    return h;
  }

 private:
  int nv_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int free_qpos_ = 0, free_dof_ = 0, base_body_ = -1;
  std::vector<int> joint_qpos_, joint_dof_;
};

}  // namespace legged_nmpc::testing
