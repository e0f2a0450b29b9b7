// Compiled once in the core: parsing a name is not on any hot path, and it builds strings.
#include "legged_nmpc/ocp/dynamics/centroidal_model_kind.h"

#include <stdexcept>
#include <string>

namespace legged_nmpc {

CentroidalModelKind centroidalModelKindFromString(const std::string& name) {
  if (name == "full_centroidal") return CentroidalModelKind::kFullCentroidal;
  if (name == "single_rigid_body") return CentroidalModelKind::kSingleRigidBody;
  throw std::invalid_argument("unknown centroidal model kind '" + name +
                              "', expected 'full_centroidal' or 'single_rigid_body'");
}

}  // namespace legged_nmpc
