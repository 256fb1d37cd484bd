// Gains files: the output of aftc-design, input of every component (--gains FILE).
// YAML (default) or JSON (by extension .json); same structure, documented in README.md.
#pragma once

#include <string>

#include "aftc/design/design.hpp"

namespace aftc {

/// Writes the design to `path` atomically (temp file + rename). Format by extension.
void write_gains_file(const DesignResult& design, const std::string& path);

/// Serializes to a string in the given format ("yaml" or "json").
std::string gains_to_string(const DesignResult& design, const std::string& format);

/// Reads a gains file; checks format/version, matrix dimensions (Ac 12x12, Bc 12x4, Cc 2x12,
/// Dc 2x4, L 10x4, M 2x2) and finiteness. Throws ConfigError naming file, field and value.
DesignResult read_gains_file(const std::string& path);

/// Reads a gains file and refuses it (ConfigError) unless it was designed for exactly the
/// vehicle parameters and fault gain of `expected`; then re-verifies it (verify_design).
DesignResult load_gains_for(const std::string& path, const VehicleConfig& expected);

}  // namespace aftc
