#include "aftc/config/yaml_fields.hpp"

#include <cmath>
#include <fstream>
#include <limits>

#include "aftc/config/config_error.hpp"

namespace aftc {

YAML::Node load_yaml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "<file>", "", "cannot open file");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "<file>", "", std::string("malformed YAML: ") + e.what());
  }
}

std::string yaml_text(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) return node.Scalar();
  // Flow style for the whole value, nested sequences and maps included, so that the text of a
  // value written in block style stays on one line of the error message.
  YAML::Emitter out;
  out.SetSeqFormat(YAML::Flow);
  out.SetMapFormat(YAML::Flow);
  out << node;
  return out.c_str();
}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(file_, path_.empty() ? "<root>" : path_, yaml_text(node_), "must be a mapping");
  }
}

void YamlMap::fail(const std::string& key, const std::string& value, const std::string& reason) const {
  throw ConfigError(file_, field(key), value, reason);
}

bool YamlMap::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined();
}

YamlMap YamlMap::map(const std::string& key) const {
  if (!has(key)) return YamlMap(YAML::Node(), file_, field(key));
  return YamlMap(node_[key], file_, field(key));
}

void YamlMap::read(const std::string& key, double& value, const std::function<bool(double)>& check,
                   const std::string& requirement) const {
  if (!has(key)) return;
  const YAML::Node n = node_[key];
  double v = 0;
  if (!n.IsScalar()) fail(key, yaml_text(n), "must be a number");
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, yaml_text(n), "must be a number");
  }
  if (!std::isfinite(v)) fail(key, yaml_text(n), "must be finite");
  if (check && !check(v)) fail(key, yaml_text(n), requirement.empty() ? "out of range" : requirement);
  value = v;
}

void YamlMap::read(const std::string& key, int& value, const std::function<bool(int)>& check,
                   const std::string& requirement) const {
  if (!has(key)) return;
  const YAML::Node n = node_[key];
  long long v = 0;
  if (!n.IsScalar()) fail(key, yaml_text(n), "must be an integer");
  try {
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    fail(key, yaml_text(n), "must be an integer");
  }
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    fail(key, yaml_text(n), "integer out of range");
  }
  if (check && !check(static_cast<int>(v))) {
    fail(key, yaml_text(n), requirement.empty() ? "out of range" : requirement);
  }
  value = static_cast<int>(v);
}

void YamlMap::read(const std::string& key, bool& value) const {
  if (!has(key)) return;
  const YAML::Node n = node_[key];
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    value = n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, yaml_text(n), "must be true or false");
  }
}

void YamlMap::read(const std::string& key, std::string& value,
                   const std::set<std::string>& allowed) const {
  if (!has(key)) return;
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail(key, yaml_text(n), "must be a string");
  const std::string v = n.Scalar();
  if (!allowed.empty() && !allowed.count(v)) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(key, v, "must be one of: " + list);
  }
  value = v;
}

void YamlMap::read_array(const std::string& key, double* values, std::size_t count,
                         const std::function<bool(double)>& check,
                         const std::string& requirement) const {
  if (!has(key)) return;
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() != count) {
    fail(key, yaml_text(n), "must be a list of " + std::to_string(count) + " numbers");
  }
  std::vector<double> tmp(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    try {
      tmp[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(item, yaml_text(n[i]), "must be a number");
    }
    if (!std::isfinite(tmp[i])) fail(item, yaml_text(n[i]), "must be finite");
    if (check && !check(tmp[i])) fail(item, yaml_text(n[i]), requirement.empty() ? "out of range" : requirement);
  }
  std::copy(tmp.begin(), tmp.end(), values);
}

void YamlMap::reject_unknown(const std::set<std::string>& known) const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (!known.count(k)) {
      std::string list;
      for (const auto& a : known) list += (list.empty() ? "" : ", ") + a;
      fail(k, "", "unknown field (known: " + list + ")");
    }
  }
}

}  // namespace aftc
