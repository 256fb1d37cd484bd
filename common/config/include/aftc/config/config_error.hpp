// aftc's error convention. Load and design time throw exceptions derived from aftc::Error
// (documented as @throws on each function); the real-time path never throws and returns
// aftc::Status (aftc/runtime/status.hpp) instead. Violated preconditions of a function (a
// programming error, not bad input) throw std::invalid_argument.
//
//   ConfigError     a configuration, scenario or gains file is wrong: names file, field, value
//   InvalidSetting  a setting breaks a rule of its component (validate_* functions, no file
//                   known yet): loaders turn it into a ConfigError naming the file
//   DesignError     a numerical design step failed (synthesis, verification, solver)
//   dds::DdsError   the middleware refused something (aftc/dds/participant.hpp)
#pragma once

#include <stdexcept>
#include <string>

namespace aftc {

/// The base of every error aftc throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigError : public Error {
 public:
  ConfigError(std::string file, std::string field, std::string value, const std::string& reason)
      : Error(file + ": field '" + field + "'" + (value.empty() ? "" : " = " + value) +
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

/// A setting that breaks a rule of its component: field (as in the YAML, e.g. "off_threshold")
/// and reason; what() is "field: reason".
class InvalidSetting : public Error {
 public:
  InvalidSetting(std::string field, std::string reason)
      : Error(field + ": " + reason), field_(std::move(field)), reason_(std::move(reason)) {}
  const std::string& field() const noexcept { return field_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string field_;
  std::string reason_;
};

/// A numerical design step failed (synthesis infeasible, verification violated, solver error).
class DesignError : public Error {
 public:
  using Error::Error;
};

}  // namespace aftc
