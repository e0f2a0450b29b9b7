#include "legged_nmpc/solver/sqp_settings.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace legged_nmpc {
namespace {

// The first violated range condition as "field: message", or "" if all hold.
std::string firstInvalidField(const SqpSettings& s) {
  std::ostringstream msg;
  auto nonNegative = [&](const char* name, double v) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      msg << name << " is " << v << ", expected a finite value >= 0";
      return false;
    }
    return true;
  };
  if (s.max_iterations < 1) {
    msg << "max_iterations is " << s.max_iterations << ", expected >= 1";
  } else if (!nonNegative("delta_tol", s.delta_tol) || !nonNegative("cost_tol", s.cost_tol) ||
             !nonNegative("g_max", s.g_max) || !nonNegative("g_min", s.g_min) ||
             !nonNegative("armijo_factor", s.armijo_factor) ||
             !nonNegative("gamma_c", s.gamma_c)) {
    // message written by nonNegative
  } else if (s.g_min > s.g_max) {
    msg << "g_min is " << s.g_min << ", expected <= g_max = " << s.g_max;
  } else if (!(s.alpha_decay > 0.0 && s.alpha_decay < 1.0)) {
    msg << "alpha_decay is " << s.alpha_decay << ", expected in (0, 1)";
  } else if (!(s.alpha_min > 0.0 && s.alpha_min <= 1.0)) {
    msg << "alpha_min is " << s.alpha_min << ", expected in (0, 1]";
  } else if (s.num_threads < 1) {
    msg << "num_threads is " << s.num_threads << ", expected >= 1";
  }
  return msg.str();
}

}  // namespace

void SqpSettings::validate() const {
  const std::string error = firstInvalidField(*this);
  if (!error.empty()) throw std::invalid_argument("SqpSettings: " + error);
}

SqpSettings loadSqpSettings(const ConfigNode& node) {
  node.expectKeys({"max_iterations", "delta_tol", "cost_tol", "g_max", "g_min", "armijo_factor",
                   "gamma_c", "alpha_decay", "alpha_min", "num_threads", "use_feedback_policy",
                   "verbose"});
  SqpSettings s;
  s.max_iterations = node.get<int>("max_iterations");
  s.delta_tol = node.get<double>("delta_tol");
  s.cost_tol = node.get<double>("cost_tol");
  s.g_max = node.get<double>("g_max");
  s.g_min = node.get<double>("g_min");
  s.armijo_factor = node.get<double>("armijo_factor");
  s.gamma_c = node.get<double>("gamma_c");
  s.alpha_decay = node.get<double>("alpha_decay");
  s.alpha_min = node.get<double>("alpha_min");
  s.num_threads = node.get<int>("num_threads");
  s.use_feedback_policy = node.get<bool>("use_feedback_policy");
  s.verbose = node.get<bool>("verbose");
  const std::string error = firstInvalidField(s);
  if (!error.empty()) {
    // The field name leads the message; name it as a key of this node.
    const std::string key = error.substr(0, error.find(' '));
    throw ConfigError(node.where(key) + ": " + error.substr(error.find(' ') + 1));
  }
  return s;
}

}  // namespace legged_nmpc
