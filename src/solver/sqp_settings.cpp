#include "legged_nmpc/solver/sqp_settings.h"
#include "legged_nmpc/common/config.h"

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
  const FilterLineSearchSettings& ls = s.line_search;
  if (s.max_iterations < 1) {
    msg << "max_iterations is " << s.max_iterations << ", expected >= 1";
  } else if (!nonNegative("delta_tol", s.delta_tol) || !nonNegative("cost_tol", s.cost_tol) ||
             !nonNegative("line_search.g_max", ls.g_max) ||
             !nonNegative("line_search.g_min", ls.g_min) ||
             !nonNegative("line_search.armijo_factor", ls.armijo_factor) ||
             !nonNegative("line_search.gamma_c", ls.gamma_c)) {
    // message written by nonNegative
  } else if (ls.g_min > ls.g_max) {
    msg << "line_search.g_min is " << ls.g_min << ", expected <= g_max = " << ls.g_max;
  } else if (!(ls.alpha_decay > 0.0 && ls.alpha_decay < 1.0)) {
    msg << "line_search.alpha_decay is " << ls.alpha_decay << ", expected in (0, 1)";
  } else if (!(ls.alpha_min > 0.0 && ls.alpha_min <= 1.0)) {
    msg << "line_search.alpha_min is " << ls.alpha_min << ", expected in (0, 1]";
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
  node.expectKeys({"max_iterations", "delta_tol", "cost_tol", "line_search", "num_threads",
                   "use_feedback_policy", "verbose"});
  SqpSettings s;
  s.max_iterations = node.get<int>("max_iterations");
  s.delta_tol = node.get<double>("delta_tol");
  s.cost_tol = node.get<double>("cost_tol");
  const ConfigNode line_search = node.child("line_search");
  line_search.expectKeys(
      {"g_max", "g_min", "armijo_factor", "gamma_c", "alpha_decay", "alpha_min"});
  s.line_search.g_max = line_search.get<double>("g_max");
  s.line_search.g_min = line_search.get<double>("g_min");
  s.line_search.armijo_factor = line_search.get<double>("armijo_factor");
  s.line_search.gamma_c = line_search.get<double>("gamma_c");
  s.line_search.alpha_decay = line_search.get<double>("alpha_decay");
  s.line_search.alpha_min = line_search.get<double>("alpha_min");
  s.num_threads = node.get<int>("num_threads");
  s.use_feedback_policy = node.get<bool>("use_feedback_policy");
  s.verbose = node.get<bool>("verbose");
  const std::string error = firstInvalidField(s);
  if (!error.empty()) {
    // The field name (a key path below this node, e.g. line_search.g_min) leads the message.
    const std::string key = error.substr(0, error.find(' '));
    throw ConfigError(node.where(key) + ": " + error.substr(error.find(' ') + 1));
  }
  return s;
}

}  // namespace legged_nmpc
