// Compiled once in the core: validating and looking up gaits happens on configuration and on
// gait requests, never per element; modeIndexAtPhase stays inline in the header.
#include "legged_nmpc/ocp/gait/gait.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace legged_nmpc {

Gait::Gait(std::string name, std::vector<ContactFlags> modes, std::vector<double> switching_times)
    : name_(std::move(name)),
      modes_(std::move(modes)),
      switching_times_(std::move(switching_times)) {
  if (modes_.empty()) throw std::invalid_argument("gait '" + name_ + "': no modes");
  if (switching_times_.size() != modes_.size() + 1) {
    throw std::invalid_argument("gait '" + name_ + "': " + std::to_string(modes_.size()) +
                                " modes need " + std::to_string(modes_.size() + 1) +
                                " switching times (one cycle, from 0 to the cycle duration), "
                                "got " + std::to_string(switching_times_.size()));
  }
  if (switching_times_.front() != 0.0) {
    throw std::invalid_argument("gait '" + name_ +
                                "': the switching times must start at 0, got " +
                                std::to_string(switching_times_.front()));
  }
  for (std::size_t k = 1; k < switching_times_.size(); ++k) {
    if (!std::isfinite(switching_times_[k]) ||
        !(switching_times_[k] > switching_times_[k - 1])) {
      throw std::invalid_argument("gait '" + name_ +
                                  "': the switching times must be strictly increasing, but "
                                  "entry " + std::to_string(k) + " (" +
                                  std::to_string(switching_times_[k]) + ") does not exceed "
                                  "entry " + std::to_string(k - 1) + " (" +
                                  std::to_string(switching_times_[k - 1]) + ")");
    }
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    leg_changes_[leg] = false;
    for (const ContactFlags& mode : modes_) {
      leg_changes_[leg] = leg_changes_[leg] || mode.inContact(leg) != modes_[0].inContact(leg);
    }
  }
}

void GaitLibrary::add(Gait gait) {
  if (contains(gait.name())) {
    throw std::invalid_argument("gait '" + gait.name() + "' is defined twice");
  }
  gaits_.push_back(std::move(gait));
}

int GaitLibrary::indexOf(const std::string& name) const {
  for (std::size_t i = 0; i < gaits_.size(); ++i) {
    if (gaits_[i].name() == name) return static_cast<int>(i);
  }
  return -1;
}

const Gait& GaitLibrary::at(const std::string& name) const {
  const int index = indexOf(name);
  if (index < 0) {
    throw std::invalid_argument("unknown gait '" + name + "' (known gaits: " + joinedNames() +
                                ")");
  }
  return gaits_[index];
}

std::vector<std::string> GaitLibrary::names() const {
  std::vector<std::string> out;
  for (const Gait& gait : gaits_) out.push_back(gait.name());
  return out;
}

std::string GaitLibrary::joinedNames() const {
  std::string out;
  for (const Gait& gait : gaits_) out += (out.empty() ? "" : ", ") + gait.name();
  return out;
}

double GaitLibrary::maxDuration() const {
  double out = 0.0;
  for (const Gait& gait : gaits_) out = std::max(out, gait.duration());
  return out;
}

}  // namespace legged_nmpc
