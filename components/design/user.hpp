// aftc-design with a user's own Controller I and observer gain (--controller-file,
// --observer-file; aftc/design/user_gains.hpp), and the export of a design's controller and
// observer gain as such files (--export-controller, --export-observer).
#pragma once

#include <string>

#include "aftc/design/design.hpp"

struct UserOptions {
  std::string controller_file;    ///< --controller-file K.yaml
  std::string observer_file;      ///< --observer-file L.yaml (empty: the built-in observer)
  std::string export_controller;  ///< --export-controller K.yaml (empty: none)
  std::string export_observer;    ///< --export-observer L.yaml (empty: none)
};

/// Makes and verifies the design of the user's files for `config`, prints its figures beside
/// those of the built-in design of `config` on the same criteria (text, or JSON with --json),
/// exports and writes the gains file (out_path, if given) at rate_hz. Returns the exit code (0);
/// throws ConfigError for a refused file, and what design() throws.
int run_user_design(const aftc::VehicleConfig& config, const UserOptions& options, const std::string& out_path,
                    double rate_hz, bool json);

/// Writes the design's Controller I and observer gain to the export files asked for.
void export_gains(const aftc::DesignResult& d, const UserOptions& options);
