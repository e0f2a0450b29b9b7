// Compiled once in the core: a set-up check, nothing gains from inlining it into its callers.
#include "legged_nmpc/runner/settings_check.h"

#include "legged_nmpc/common/config.h"

namespace legged_nmpc {

void checkSettingsFitTogether(const MpcSettings& mpc, const WbcSettings& wbc,
                              const GaitLibrary& gaits, const std::string& mpc_file,
                              const std::string& wbc_file, const std::string& gaits_file) {
  if (!gaits.contains(mpc.initial_gait)) {
    throw ConfigError(mpc_file + ": key 'initial_gait': unknown gait '" + mpc.initial_gait +
                      "' (" + gaits_file + " has: " + gaits.joinedNames() + ")");
  }
  // Past max_policy_age the robot would spend part of every period in safe mode (measured:
  // 99 % of a trot at 260 ms latency).
  const double period = 1.0 / mpc.rate_hz;
  const bool fixed = mpc.latency_mode == LatencyMode::kFixed;
  const double oldest = period + (fixed ? 1e-3 * mpc.latency_ms : 0.0);
  if (oldest > wbc.max_policy_age) {
    throw ConfigError(mpc_file + ": keys " +
                      (fixed ? "'latency_ms' + 1 / 'rate_hz' = " : "1 / 'rate_hz' = ") +
                      std::to_string(oldest) + " s exceeds " + wbc_file +
                      ": key 'max_policy_age' = " + std::to_string(wbc.max_policy_age) +
                      " s: every policy would go stale before the next one arrives");
  }
}

}  // namespace legged_nmpc
