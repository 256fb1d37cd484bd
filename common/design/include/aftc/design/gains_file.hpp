// Gains files: the output of aftc-design, input of every component (--gains FILE).
// YAML (default) or JSON (by extension .json); same structure, documented in README.md.
#pragma once

#include <string>

#include "aftc/design/design.hpp"

namespace aftc {

/// Loop rate of the `sampled` section unless told otherwise [Hz] (aftc-design --rate).
constexpr double kDefaultGainsRateHz = 1000.0;

/// Writes the design to `path` atomically (temp file + rename). Format by extension. Next to the
/// continuous gains it writes the controller and observer sampled at rate_hz (`sampled`: the
/// exact ZOH matrices of aftc/model/sampled_gains.hpp, with the rate).
void write_gains_file(const DesignResult& design, const std::string& path, double rate_hz = kDefaultGainsRateHz);

/// Serializes to a string in the given format ("yaml" or "json").
std::string gains_to_string(const DesignResult& design, const std::string& format,
                            double rate_hz = kDefaultGainsRateHz);

/// Reads a gains file; checks format/version, matrix dimensions (for Controller I's order n:
/// Ac n x n, Bc n x 4, Cc 2 x n, Dc 2 x 4; L 10x4, M 2x2) and finiteness, and that the sampled
/// matrices equal the exact ZOH of the continuous ones at their rate (within 1e-12 of each
/// matrix's largest entry; the result's sampled_rate_hz is that rate). A controller given in
/// discrete time (controller.time: discrete) is its sampled matrices, and Ac..Dc must be their
/// continuous equivalent (continuous_equivalent_zoh). Throws ConfigError naming file, field and value.
DesignResult read_gains_file(const std::string& path);

/// Reads a gains file and refuses it (ConfigError) unless it was designed for exactly the
/// vehicle parameters and fault gain of `expected`; then re-verifies it (verify_design).
DesignResult load_gains_for(const std::string& path, const VehicleConfig& expected);

}  // namespace aftc
