// A user's own Controller I and observer gain (aftc-design --controller-file, --observer-file):
// the two files, and the verified design made from them. docs/own_gains.md describes both files.
//
//   controller file:  time: continuous | discrete,  rate_hz (discrete only),
//                     Ac (n x n), Bc (n x 4), Cc (2 x n), Dc (2 x 4), any order n >= 0
//                     (n = 0: Ac: [], Bc: [], Cc: [] or [[], []], a static u = Dc y);
//                     inputs y = [zs' m/s, phi' rad/s, defl_f m, defl_r m], outputs u = [uf, ur] N,
//                     positive feedback (u = K y), as Controller I of docs/MODEL.md
//   observer file:    L (10 x 4), the gain of the augmented state of docs/MODEL.md
#pragma once

#include <optional>
#include <string>

#include "aftc/design/design.hpp"

namespace aftc {

/// A controller as read from its file.
struct UserController {
  Controller K;                                ///< continuous (time: continuous)
  DiscreteController discrete;  ///< time: discrete (given()): its matrices (K: unset)
};

/// Reads a controller file. Throws ConfigError naming file, field and value: unknown keys, a
/// missing or bad `time`/`rate_hz`, matrices of the wrong size, entries not finite numbers.
UserController read_controller_file(const std::string& path);

/// Reads an observer file (L, 10 x 4). Throws ConfigError as read_controller_file.
Matrix read_observer_file(const std::string& path);

/// Writes Controller I of `gains` as a controller file (discrete if it was given so, else
/// continuous), 17 significant digits: read back, it is the same controller bit for bit.
/// Throws ConfigError if the file cannot be written.
void write_controller_file(const LoopGains& gains, const std::string& path);

/// Writes the observer gain L as an observer file, as write_controller_file.
void write_observer_file(const Matrix& L, const std::string& path);

/// Where the user's matrices came from (for messages).
struct UserFiles {
  std::string controller;
  std::string observer;  ///< empty: the observer of `config` is designed as usual
};

/// The design of `config` with the user's Controller I and, if given, observer gain (else the
/// built-in observer): design.controller.method (and design.observer.method) user. A discrete
/// controller must be at rate_hz, the loop rate. Checks the loop of the vehicle and the
/// controller (continuous, and sampled at rate_hz: spectral radius < 1) and the observer error
/// system (continuous and sampled) for stability, then verify_design computes the figures (the
/// paper's H-infinity norm, the comfort H2 costs, the observer norm; no bound applies).
/// Throws ConfigError naming the file, field and value (with the figures) for a refused input.
DesignResult user_design(const VehicleConfig& config, const UserController& K, const std::optional<Matrix>& L,
                         const UserFiles& files, double rate_hz);

}  // namespace aftc
