// Compiled once in the core: PolicyDelay is not a template; its set-up and its once-per-step
// submit/advance gain nothing from being inlined into the runner.
#include "legged_nmpc/runner/policy_delay.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace legged_nmpc {

PolicyDelay::PolicyDelay(int horizon, int max_pending) : active_(horizon) {
  if (max_pending < 1) {
    throw std::invalid_argument("PolicyDelay: max_pending must be >= 1, got " +
                                std::to_string(max_pending));
  }
  slots_.reserve(static_cast<std::size_t>(max_pending));
  for (int i = 0; i < max_pending; ++i) slots_.emplace_back(horizon);
  release_.assign(static_cast<std::size_t>(max_pending), 0);
}

void PolicyDelay::submit(const Policy& policy, long step, long delay_steps) {
  if (delay_steps <= 0) {
    active_ = policy;
    count_ = 0;
    return;
  }
  long release = step + delay_steps;
  if (count_ > 0) release = std::max(release, release_[slot(count_ - 1)]);
  if (count_ == capacity()) --count_;  // full: the newest pending one is replaced
  const std::size_t s = slot(count_);
  slots_[s] = policy;
  release_[s] = release;
  ++count_;
}

bool PolicyDelay::advance(long step) {
  bool changed = false;
  while (count_ > 0 && release_[head_] <= step) {
    std::swap(active_, slots_[head_]);  // no copy of the gains; the slot is free now
    head_ = (head_ + 1) % slots_.size();
    --count_;
    changed = true;
  }
  return changed;
}

}  // namespace legged_nmpc
