// Compiled once in the core: shiftGuess runs once per MPC update, nothing gains from inlining it.
#include "legged_nmpc/mpc/warm_start.h"

#include <stdexcept>
#include <string>

namespace legged_nmpc {

void shiftGuess(const Policy& previous, const std::vector<double>& times,
                const std::vector<ContactFlags>& contacts, double mass, double gravity,
                std::vector<Eigen::VectorXd>* x, std::vector<Eigen::VectorXd>* u) {
  const int n = static_cast<int>(contacts.size());
  if (static_cast<int>(times.size()) != n + 1 || n < 1) {
    throw std::invalid_argument("shiftGuess: " + std::to_string(times.size()) + " times for " +
                                std::to_string(contacts.size()) + " intervals (need N + 1)");
  }
  if (!previous.valid || previous.horizon() < 1) {
    throw std::invalid_argument("shiftGuess: the previous policy is not valid");
  }
  if (x->size() != times.size()) x->resize(times.size());
  if (u->size() != contacts.size()) u->resize(contacts.size());
  const double t_end = previous.endTime();
  const StateVector& x_end = previous.states.back();
  PolicySample sample;
  for (int k = 0; k <= n; ++k) {
    Eigen::VectorXd& xk = (*x)[static_cast<std::size_t>(k)];
    const double t = times[static_cast<std::size_t>(k)];
    if (t <= t_end) {
      previous.evaluate(t, &sample);
      xk = sample.x;
    } else {
      xk = x_end;
      xk.segment<2>(state_index::kBasePosition) +=
          (t - t_end) * x_end.segment<2>(state_index::kComVelocity);
    }
  }
  InputVector u_new;
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double tm = 0.5 * (times[i] + times[i + 1]);
    const ContactFlags c = contacts[i];
    previous.evaluate(tm, &sample);
    Eigen::VectorXd& uk = (*u)[i];
    if (tm < t_end && sample.contacts == c) {
      uk = sample.u;
      continue;
    }
    gravityCompensatingInput(c, mass, gravity, &u_new);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (sample.contacts.inContact(leg) == c.inContact(leg)) {
        u_new.segment<kJointsPerLeg>(input_index::jointVelocities(leg)) =
            sample.u.segment<kJointsPerLeg>(input_index::jointVelocities(leg));
      }
    }
    uk = u_new;
  }
}

}  // namespace legged_nmpc
