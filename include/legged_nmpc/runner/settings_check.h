#pragma once
/// @file settings_check.h
/// Checks of settings that are valid one by one but not together (mpc.yaml vs wbc.yaml vs
/// gaits.yaml), shared by the lockstep runner and the ROS mpc node. No MuJoCo, no ROS.

#include <string>

#include "legged_nmpc/control/wbc_settings.h"
#include "legged_nmpc/mpc/mpc_settings.h"
#include "legged_nmpc/ocp/gait/gait.h"

namespace legged_nmpc {

/// Checks across files (each value is valid on its own): mpc.yaml's initial_gait is in
/// gaits.yaml, and a policy does not go stale (older than the WBC's max_policy_age) before the
/// next one arrives — it gets as old as latency + MPC period (fixed latency; the period alone
/// when the latency is measured). Throws ConfigError naming the files and keys. Used by the
/// runner and the ROS mpc node.
void checkSettingsFitTogether(const MpcSettings& mpc, const WbcSettings& wbc,
                              const GaitLibrary& gaits, const std::string& mpc_file,
                              const std::string& wbc_file, const std::string& gaits_file);

}  // namespace legged_nmpc
