// Reading typed, validated fields from a YAML tree with errors that name the file and the
// dotted field path. Used by every config/scenario/gains loader.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <set>
#include <string>
#include <vector>

namespace aftc {

/// Loads a YAML file; throws ConfigError (field "<file>") if missing or malformed.
YAML::Node load_yaml_file(const std::string& path);

/// A cursor into a YAML mapping that knows its file and path, for error messages.
class YamlMap {
 public:
  YamlMap(YAML::Node node, std::string file, std::string path);

  /// True if the key exists.
  bool has(const std::string& key) const;
  /// Sub-mapping (throws if present but not a mapping; returns an empty map if absent).
  YamlMap map(const std::string& key) const;
  /// Reads a finite double if present (else keeps `value`), then checks `check` (if given);
  /// `requirement` describes the check in the error message (e.g. "must be > 0").
  void read(const std::string& key, double& value,
            const std::function<bool(double)>& check = {}, const std::string& requirement = "") const;
  void read(const std::string& key, int& value, const std::function<bool(int)>& check = {},
            const std::string& requirement = "") const;
  void read(const std::string& key, bool& value) const;
  void read(const std::string& key, std::string& value,
            const std::set<std::string>& allowed = {}) const;
  /// Fixed-length numeric list.
  void read_array(const std::string& key, double* values, std::size_t count,
                  const std::function<bool(double)>& check = {}, const std::string& requirement = "") const;
  /// Rejects keys not in `known` (typos must not be silently ignored).
  void reject_unknown(const std::set<std::string>& known) const;

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& reason) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

/// Scalar text of a node for error messages.
std::string yaml_text(const YAML::Node& node);

}  // namespace aftc
