#pragma once
/// @file warm_start.h
/// The warm start of a real-time iteration: the previous solution shifted onto the new time
/// grid (paper §4, "warm-started with the previous solution"; the reference toolbox does the
/// same with its primal solution interpolation).
///
/// New nodes t'_0..t'_N (they move with the clock and with the mode switches inside the
/// horizon), new contact flags c'_k per interval. Per node / interval:
///  * x'_k = x*(t'_k) of the previous policy (linear interpolation, policy.h) while
///    t'_k ≤ t_N; beyond the previous horizon (the new tail) the last state x_N, with the base
///    position moved on at its CoM velocity (a walking plan ends moving, not standing).
///  * u'_k = u*(t'_mid) of the previous policy at the interval midpoint if the previous plan
///    has the same contact flags there (the same phase of the same gait: its forces and swing
///    joint velocities stay meaningful). Otherwise — the new tail, or a phase the previous plan
///    did not have (a gait switch request) — the forces are those of the new contact pattern,
///    m·g / n_stance on the z axis of every stance foot and zero on swing feet (the reference
///    input, and exactly what the OCP's swing constraint f = 0 demands), and the joint
///    velocities of legs whose contact flag changed are zeroed (their old motion belongs to a
///    different phase).
/// Allocation-free when @p x and @p u already have N + 1 and N entries of size 24.

#include <Eigen/Core>
#include <vector>

#include "legged_nmpc/mpc/policy.h"
#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc {

/// The reference input of @p contacts: m·g / n_stance on stance z, 0 elsewhere (24). A flight
/// phase (no stance foot) gets zero forces.
inline void gravityCompensatingInput(ContactFlags contacts, double mass, double gravity,
                                     InputVector* u) {
  u->setZero();
  const int n = contacts.numStance();
  if (n == 0) return;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (contacts.inContact(leg)) (*u)(input_index::contactForce(leg) + 2) = mass * gravity / n;
  }
}

/// Shifts the valid policy @p previous onto the nodes @p times (N + 1) with the contact flags
/// @p contacts (N) into the guess @p x (N + 1) and @p u (N) (see the file comment). @p mass (kg)
/// and @p gravity (m/s²) give the forces of a new contact pattern. Throws std::invalid_argument
/// only for inconsistent sizes (N mismatch) or an invalid @p previous.
void shiftGuess(const Policy& previous, const std::vector<double>& times,
                const std::vector<ContactFlags>& contacts, double mass, double gravity,
                std::vector<Eigen::VectorXd>* x, std::vector<Eigen::VectorXd>* u);

}  // namespace legged_nmpc
