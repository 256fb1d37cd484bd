// aftc-design --compare (compare.cpp): passive, the paper's Controller I and the ISO comfort
// designs side by side, without DDS (no topics).
//   Inputs : the vehicle config; random-road simulations of --duration s (>= 10) at 1 kHz, seeded.
//   Outputs: a table (stdout), compare.json (RMS: zs'' m/s^2, Wk-weighted zs'' m/s^2, deflections m,
//            tyre loads N; exact covariance RMS beside the simulated), frequency_response.csv
//            (|zs''/zr| in 1/s^2 against frequency in Hz) in the --out directory.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "aftc/config/vehicle_config.hpp"

struct CompareOptions {
  std::string out_dir;
  double duration_s = 120.0;  ///< random-road simulation length [s]
  std::uint64_t seed = 1;
  bool json = false;
  const std::atomic<bool>* stop = nullptr;  ///< set (by a signal): stop, write nothing, return 130
};

/// Runs the comparison for the vehicle of `base` and writes OUT/compare.json and
/// OUT/frequency_response.csv. Returns the exit code (0, 2 if OUT cannot be created, 130 if
/// options.stop was set before the table was complete: nothing is written); throws what design()
/// and the simulation throw.
int run_compare(const aftc::VehicleConfig& base, const CompareOptions& options);
