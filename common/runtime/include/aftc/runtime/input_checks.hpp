// Documented rules for inputs that arrive over the wire (samples and commands). Pure; used by
// the components on their real-time path (noexcept, no allocation).
//
//   measurement y = [zs' m/s, phi' rad/s, defl_f m, defl_r m] is rejected when a value is not
//   finite or beyond what the vehicle can physically do: |zs'| > 20 m/s, |phi'| > 10 rad/s,
//   |defl| > max_deflection_m (default 0.3 m, beyond any suspension travel).
//   command u [N] is rejected when not finite and clamped to +-command_limit_n (default 20 kN).
#pragma once

#include <array>
#include <cmath>

#include "aftc/runtime/status.hpp"

namespace aftc {

struct InputLimits {
  double max_heave_velocity_m_s = 20.0;
  double max_pitch_rate_rad_s = 10.0;
  double max_deflection_m = 0.3;
  double command_limit_n = 20000.0;
};

/// Ok if the measurement is acceptable, else InvalidInput with a static reason.
inline Status check_measurement(const std::array<double, 4>& y, const InputLimits& l) noexcept {
  for (double v : y) {
    if (!std::isfinite(v)) return Status::InvalidInput("not a finite number");
  }
  if (std::abs(y[0]) > l.max_heave_velocity_m_s) return Status::InvalidInput("heave velocity beyond 20 m/s");
  if (std::abs(y[1]) > l.max_pitch_rate_rad_s) return Status::InvalidInput("pitch rate beyond 10 rad/s");
  if (std::abs(y[2]) > l.max_deflection_m || std::abs(y[3]) > l.max_deflection_m) {
    return Status::InvalidInput("deflection beyond the physical travel");
  }
  return Status::Ok();
}

/// Clamps a finite command to the limit; returns true if it had to.
[[nodiscard]] inline bool clamp_command(std::array<double, 2>& u, const InputLimits& l) noexcept {
  bool clamped = false;
  for (double& v : u) {
    if (v > l.command_limit_n) { v = l.command_limit_n; clamped = true; }
    if (v < -l.command_limit_n) { v = -l.command_limit_n; clamped = true; }
  }
  return clamped;
}

}  // namespace aftc
