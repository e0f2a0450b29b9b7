#include "legged_nmpc/common/config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace legged_nmpc {
namespace {

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a sequence of " + std::to_string(node.size());
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "nothing";
  }
}

template <typename T>
const char* typeName();
template <>
const char* typeName<double>() { return "a number"; }
template <>
const char* typeName<int>() { return "an integer"; }
template <>
const char* typeName<bool>() { return "a boolean (true/false)"; }
template <>
const char* typeName<std::string>() { return "a string"; }

// yaml-cpp accepts "1e3" as int-convertible? It does not; and it converts "nan" to double
// silently. We accept finite numbers only: a NaN in a config file is always a mistake.
template <typename T>
bool convert(const YAML::Node& node, T* out) {
  if (!node.IsScalar()) return false;
  try {
    *out = node.as<T>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return true;
}
template <>
bool convert<double>(const YAML::Node& node, double* out) {
  if (!node.IsScalar()) return false;
  try {
    *out = node.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return std::isfinite(*out);
}
template <>
bool convert<std::string>(const YAML::Node& node, std::string* out) {
  if (!node.IsScalar()) return false;
  *out = node.Scalar();
  return true;
}

}  // namespace

ConfigNode ConfigNode::loadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the file (does it exist?)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return loadString(buffer.str(), path);
}

ConfigNode ConfigNode::loadString(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": malformed YAML at line " + std::to_string(e.mark.line + 1) +
                      ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  return ConfigNode(root, origin, "");
}

ConfigNode::ConfigNode(YAML::Node node, std::string file, std::string key_path)
    : node_(std::move(node)), file_(std::move(file)), key_path_(std::move(key_path)) {}

std::string ConfigNode::childPath(const std::string& key) const {
  return key_path_.empty() ? key : key_path_ + "." + key;
}

std::string ConfigNode::indexPath(std::size_t index) const {
  return key_path_ + "[" + std::to_string(index) + "]";
}

std::string ConfigNode::where(const std::string& key) const {
  const std::string path = key.empty() ? key_path_ : childPath(key);
  if (path.empty()) return file_;
  return file_ + ": key '" + path + "'";
}

void ConfigNode::fail(const std::string& key, const std::string& message) const {
  throw ConfigError(where(key) + ": " + message);
}

bool ConfigNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

ConfigNode ConfigNode::child(const std::string& key) const {
  if (!node_.IsMap()) fail("", "expected a map with key '" + key + "', got " + describe(node_));
  const YAML::Node c = node_[key];
  if (!c.IsDefined()) fail(key, "missing (required)");
  return ConfigNode(c, file_, childPath(key));
}

std::optional<ConfigNode> ConfigNode::optionalChild(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return child(key);
}

std::size_t ConfigNode::size() const {
  if (!node_.IsSequence()) fail("", "expected a sequence, got " + describe(node_));
  return node_.size();
}

ConfigNode ConfigNode::at(std::size_t index) const {
  if (index >= size()) fail("", "index " + std::to_string(index) + " out of range");
  return ConfigNode(node_[index], file_, indexPath(index));
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.Scalar());
  return out;
}

void ConfigNode::expectKeys(const std::vector<std::string>& allowed) const {
  if (node_.IsNull()) return;
  if (!node_.IsMap()) fail("", "expected a map, got " + describe(node_));
  std::vector<std::string> seen;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    bool known = false;
    for (const auto& a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(key, "unknown key (known keys here: " + list + ")");
    }
    // YAML forbids repeated keys, but the parser keeps both and lookups see only the first:
    // "duration: 1" then "duration: 2" would silently run for 1 s.
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      fail(key, "key given twice (a YAML map's keys must be unique)");
    }
    seen.push_back(key);
  }
}

template <typename T>
T ConfigNode::as() const {
  T value{};
  if (!convert<T>(node_, &value)) {
    fail("", std::string("expected ") + typeName<T>() + ", got " + describe(node_));
  }
  return value;
}

template <typename T>
T ConfigNode::get(const std::string& key) const {
  return child(key).as<T>();
}

std::vector<double> ConfigNode::getNumbers(const std::string& key, int expected_size) const {
  const ConfigNode c = child(key);
  if (!c.node_.IsSequence()) fail(key, "expected a sequence of numbers, got " + describe(c.node_));
  if (expected_size >= 0 && static_cast<int>(c.node_.size()) != expected_size) {
    fail(key, "expected a sequence of " + std::to_string(expected_size) + " numbers, got " +
                  describe(c.node_));
  }
  std::vector<double> out(c.node_.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = c.at(i).as<double>();
  return out;
}

Eigen::VectorXd ConfigNode::getVector(const std::string& key, int expected_size) const {
  const std::vector<double> v = getNumbers(key, expected_size);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::vector<std::string> ConfigNode::getStrings(const std::string& key, int expected_size) const {
  const ConfigNode c = child(key);
  if (!c.node_.IsSequence()) fail(key, "expected a sequence of strings, got " + describe(c.node_));
  if (expected_size >= 0 && static_cast<int>(c.node_.size()) != expected_size) {
    fail(key, "expected a sequence of " + std::to_string(expected_size) + " strings, got " +
                  describe(c.node_));
  }
  std::vector<std::string> out(c.node_.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = c.at(i).as<std::string>();
  return out;
}

template double ConfigNode::get<double>(const std::string&) const;
template int ConfigNode::get<int>(const std::string&) const;
template bool ConfigNode::get<bool>(const std::string&) const;
template std::string ConfigNode::get<std::string>(const std::string&) const;
template double ConfigNode::as<double>() const;
template int ConfigNode::as<int>() const;
template bool ConfigNode::as<bool>() const;
template std::string ConfigNode::as<std::string>() const;

}  // namespace legged_nmpc
