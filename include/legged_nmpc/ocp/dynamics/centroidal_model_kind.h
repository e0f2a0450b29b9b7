#pragma once
/// @file centroidal_model_kind.h
/// The choice of centroidal model (centroidal_dynamics.h explains both kinds), on its own so
/// that settings can name it without pulling in the dynamics.

#include <string>

namespace legged_nmpc {

/// Which centroidal model f(s, u) evaluates (see centroidal_dynamics.h).
enum class CentroidalModelKind {
  kFullCentroidal,   ///< mass properties and A_j from the actual joint configuration
  kSingleRigidBody,  ///< mass properties frozen at the nominal joints, A_j = 0
};

/// "full_centroidal" / "single_rigid_body".
inline const char* to_string(CentroidalModelKind kind) {
  return kind == CentroidalModelKind::kFullCentroidal ? "full_centroidal" : "single_rigid_body";
}

/// Parses "full_centroidal" / "single_rigid_body"; throws std::invalid_argument otherwise.
CentroidalModelKind centroidalModelKindFromString(const std::string& name);

}  // namespace legged_nmpc
