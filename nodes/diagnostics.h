#pragma once
/// @file diagnostics.h
/// The small helpers every node uses to fill its diagnostic_msgs/DiagnosticStatus: one
/// key/value pair, and a number formatted with printf conventions. Shared by the nodes so that
/// every /diagnostics entry is written the same way.

#include <diagnostic_msgs/KeyValue.h>

#include <cstdio>
#include <string>

namespace legged_nmpc {

/// A diagnostic key/value pair.
inline diagnostic_msgs::KeyValue keyValue(const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  return kv;
}

/// @p x formatted with the printf format @p fmt (one double conversion, e.g. "%.3f").
inline std::string formatNumber(const char* fmt, double x) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, x);
  return buf;
}

}  // namespace legged_nmpc
