#pragma once
/// @file config.h
/// Strict YAML configuration. Every value is read through a ConfigNode that knows the file it
/// came from and the key path that leads to it, so that every error names both:
///
///     config/anymal_c/task.yaml: key 'cost.Q.base_position': expected a sequence of 3 numbers,
///     got a sequence of 2
///
/// Rules (the opposite of "config sprawl with silent defaults"):
///  * a required key that is missing is an error;
///  * a key that the reader does not know, or a key given twice, is an error (call expectKeys());
///  * a value of the wrong type or size is an error.
/// Optional keys exist only where the reader says so explicitly (getOptional / has).

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace legged_nmpc {

/// Error in a configuration file; the message names the file and the key.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A node of a YAML document with its provenance (file + key path).
class ConfigNode {
 public:
  /// Parses @p path; throws ConfigError naming the file if it is missing or malformed.
  static ConfigNode loadFile(const std::string& path);
  /// Parses YAML text (tests, inline configs); @p origin is used as the "file" in messages.
  static ConfigNode loadString(const std::string& text, const std::string& origin);

  ConfigNode(YAML::Node node, std::string file, std::string key_path);

  const std::string& file() const { return file_; }
  /// Dotted key path of this node inside its file ("" for the root).
  const std::string& key_path() const { return key_path_; }
  /// "FILE: key 'a.b'" — the prefix of every error about this node or one of its keys.
  std::string where(const std::string& key = "") const;

  bool isMap() const { return node_.IsMap(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool isScalar() const { return node_.IsScalar(); }
  bool has(const std::string& key) const;

  /// Required child; throws if this node is not a map or the key is missing.
  ConfigNode child(const std::string& key) const;
  /// Optional child.
  std::optional<ConfigNode> optionalChild(const std::string& key) const;
  /// Sequence access.
  std::size_t size() const;
  ConfigNode at(std::size_t index) const;

  /// Throws if this node is a map holding a key that is not in @p allowed.
  void expectKeys(const std::vector<std::string>& allowed) const;
  /// Keys of a map, in file order.
  std::vector<std::string> keys() const;

  /// Required scalar value of @p key (double, int, bool, std::string supported).
  template <typename T>
  T get(const std::string& key) const;
  /// Optional scalar: @p fallback when the key is absent, an error when it is malformed.
  template <typename T>
  T getOptional(const std::string& key, const T& fallback) const {
    return has(key) ? get<T>(key) : fallback;
  }
  /// This node itself as a scalar.
  template <typename T>
  T as() const;

  /// Required sequence of numbers; @p expected_size < 0 accepts any length.
  std::vector<double> getNumbers(const std::string& key, int expected_size = -1) const;
  /// Required sequence of numbers as an Eigen vector of @p expected_size (or any if < 0).
  Eigen::VectorXd getVector(const std::string& key, int expected_size = -1) const;
  /// Required sequence of strings.
  std::vector<std::string> getStrings(const std::string& key, int expected_size = -1) const;

  const YAML::Node& yaml() const { return node_; }

 private:
  std::string childPath(const std::string& key) const;
  std::string indexPath(std::size_t index) const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  YAML::Node node_;
  std::string file_;
  std::string key_path_;
};

}  // namespace legged_nmpc
