// Compiled once in the core: the Scalar = double, Eigen::VectorXd instantiations of the
// rigid-body algorithms and of RobotDataTpl<double>, declared extern in their headers so that
// callers with these types link here instead of instantiating the templates in every
// translation unit. One file for all of them, not one per header: they share kinematics.h and
// robot_data.h, and each further file would only parse the same Eigen and model headers again.
#define LEGGED_NMPC_MODEL_EXPLICIT_INSTANTIATION
#include "legged_nmpc/model/centroidal.h"
#include "legged_nmpc/model/crba.h"
#include "legged_nmpc/model/kinematics.h"
#include "legged_nmpc/model/rnea.h"
#include "legged_nmpc/model/robot_data.h"

namespace legged_nmpc {

// robot_data.h
template class RobotDataTpl<double>;

// kinematics.h
template const std::vector<SE3Tpl<double>>& forwardKinematics<double, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&);
template const std::vector<SE3Tpl<double>>&
forwardKinematics<double, Eigen::VectorXd, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&,
    const Eigen::MatrixBase<Eigen::VectorXd>&);
template const std::vector<Vector3Tpl<double>>& footPositions<double>(
    const RobotModel&, RobotDataTpl<double>&);
template const std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>>&
computeFootJacobians<double>(const RobotModel&, RobotDataTpl<double>&);
template const std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>>&
footJacobians<double, Eigen::VectorXd>(const RobotModel&, RobotDataTpl<double>&,
                                       const Eigen::MatrixBase<Eigen::VectorXd>&);
template const std::vector<Vector6Tpl<double>>&
footBiasAccelerations<double, Eigen::VectorXd, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&,
    const Eigen::MatrixBase<Eigen::VectorXd>&);

// rnea.h
template const Eigen::VectorXd&
rnea<double, Eigen::VectorXd, Eigen::VectorXd, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&,
    const Eigen::MatrixBase<Eigen::VectorXd>&, const Eigen::MatrixBase<Eigen::VectorXd>&);
template const Eigen::VectorXd& nonLinearEffects<double, Eigen::VectorXd, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&,
    const Eigen::MatrixBase<Eigen::VectorXd>&);
template const Eigen::VectorXd& computeGeneralizedGravity<double, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&);

// crba.h
template const Eigen::MatrixXd& crba<double, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&);

// centroidal.h
template const Vector3Tpl<double>& centerOfMass<double, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&);
template const Vector3Tpl<double>& centerOfMass<double, Eigen::VectorXd, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&,
    const Eigen::MatrixBase<Eigen::VectorXd>&);
template const Eigen::Matrix<double, 6, Eigen::Dynamic>&
centroidalMomentumMatrix<double, Eigen::VectorXd>(const RobotModel&, RobotDataTpl<double>&,
                                                  const Eigen::MatrixBase<Eigen::VectorXd>&);
template const Vector6Tpl<double>& centroidalMomentum<double, Eigen::VectorXd, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&,
    const Eigen::MatrixBase<Eigen::VectorXd>&);

}  // namespace legged_nmpc
