#include <stdexcept>
#include <string>
#include <vector>

#include "legged_nmpc/common/config.h"
#include "legged_nmpc/ocp/gait/gait.h"

namespace legged_nmpc {

GaitLibrary loadGaitLibrary(const std::string& path) {
  return loadGaitLibrary(ConfigNode::loadFile(path));
}

GaitLibrary loadGaitLibrary(const ConfigNode& root) {
  root.expectKeys({"gaits"});
  const ConfigNode gaits = root.child("gaits");
  if (!gaits.isMap() || gaits.keys().empty()) {
    throw ConfigError(gaits.where() + ": expected a map of gait name -> {modes, switching_times}");
  }
  GaitLibrary library;
  for (const std::string& name : gaits.keys()) {
    const ConfigNode node = gaits.child(name);
    if (!node.isMap()) {
      throw ConfigError(node.where() + ": expected a map with keys modes, switching_times");
    }
    node.expectKeys({"modes", "switching_times"});

    const std::vector<std::string> mode_names = node.getStrings("modes");
    const ConfigNode modes_node = node.child("modes");
    std::vector<ContactFlags> modes;
    for (std::size_t k = 0; k < mode_names.size(); ++k) {
      try {
        modes.push_back(ContactFlags::parse(mode_names[k]));
      } catch (const std::invalid_argument& e) {
        throw ConfigError(modes_node.at(k).where() + ": " + e.what());
      }
    }
    if (modes.empty()) throw ConfigError(node.where("modes") + ": needs at least one mode");

    const std::vector<double> times = node.getNumbers("switching_times");
    // Gait's constructor is the single place where a cycle is validated (count, start at 0,
    // strictly increasing); here its message gets the file and key in front.
    try {
      library.add(Gait(name, modes, times));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(node.where("switching_times") + ": " + e.what());
    }
  }
  return library;
}

}  // namespace legged_nmpc
