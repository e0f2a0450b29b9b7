// Compiled once in the core: evaluate() is not a template (linearize(), which writes into the
// caller's matrix types, stays in the header).
#include "legged_nmpc/ocp/cost/foot_constraints.h"

namespace legged_nmpc {

int FootConstraints::evaluate(CentroidalDynamics& dynamics, const StateVector& s,
                              const InputVector& u, ContactFlags contacts,
                              const SwingConstraintReference& ref, double position_gain,
                              Residual* h) {
  int row = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Eigen::Vector3d v = dynamics.footVelocity(s, u, leg);
    if (contacts.inContact(leg)) {
      h->segment<3>(row) = v;
      row += 3;
    } else {
      h->segment<3>(row) = u.segment<3>(input_index::contactForce(leg));
      (*h)(row + 3) = v.z() - ref.z_velocity(leg);
      if (position_gain != 0.0) {
        const double z = dynamics.footPosition(s, u, leg).z();  // cached kinematics
        (*h)(row + 3) -= position_gain * (ref.z_position(leg) - z);
      }
      row += 4;
    }
  }
  return row;
}

}  // namespace legged_nmpc
