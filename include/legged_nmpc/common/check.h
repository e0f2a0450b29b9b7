#pragma once
/// @file check.h
/// Argument checks at API boundaries. They throw std::invalid_argument with a message that says
/// what was expected, what was given and (optionally) a hint — never use them inside the control
/// loop, where routines return a status instead.

#include <sstream>
#include <stdexcept>
#include <string>

namespace legged_nmpc {

/// Throws std::invalid_argument("<what> has size <got>, expected <expected>[; hint: <hint>]").
inline void checkSize(const char* what, long got, long expected, const char* hint = nullptr) {
  if (got == expected) return;
  std::ostringstream msg;
  msg << what << " has size " << got << ", expected " << expected;
  if (hint != nullptr) msg << "; hint: " << hint;
  throw std::invalid_argument(msg.str());
}

/// Throws std::invalid_argument("<what> has shape RxC, expected ExF").
inline void checkShape(const char* what, long rows, long cols, long expected_rows,
                       long expected_cols) {
  if (rows == expected_rows && cols == expected_cols) return;
  std::ostringstream msg;
  msg << what << " has shape " << rows << "x" << cols << ", expected " << expected_rows << "x"
      << expected_cols;
  throw std::invalid_argument(msg.str());
}

}  // namespace legged_nmpc
