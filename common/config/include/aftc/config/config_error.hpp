// Errors raised while loading or validating configuration, scenario and gains files.
// The message always names the file, the field (a dotted YAML path) and the offending value,
// so that a user can fix the input without reading code.
#pragma once

#include <stdexcept>
#include <string>

namespace aftc {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string field, std::string value, const std::string& reason)
      : std::runtime_error(file + ": field '" + field + "'" + (value.empty() ? "" : " = " + value) +
                           ": " + reason),
        file_(std::move(file)),
        field_(std::move(field)),
        value_(std::move(value)) {}

  const std::string& file() const noexcept { return file_; }
  const std::string& field() const noexcept { return field_; }
  const std::string& value() const noexcept { return value_; }

 private:
  std::string file_;
  std::string field_;
  std::string value_;
};

/// A numerical design step failed (synthesis infeasible, verification violated, solver error).
class DesignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace aftc
