// The stationary random road as a spectrum (what the covariance analyses need), apart from the
// time-domain profile generator of aftc/runtime/road.hpp:
//   q' = -2 pi f0 q + 2 pi n0 sqrt(Gq(n0) v) w,  f0 = cutoff_per_m v,  n0 = 0.1 1/m,
// w white with E[w(t) w(t')] = white_noise_intensity delta(t - t').
#pragma once

namespace aftc {

struct RandomRoadSpectrum {
  double speed_m_s = 0;              ///< vehicle speed v [m/s]
  double roughness_gq_m3 = 0;        ///< Gq(n0) [m^3]
  double cutoff_per_m = 0.011;       ///< f0 / v [1/m]
  double white_noise_intensity = 0.5;  ///< 0.5: one-sided unit PSD (ISO 8608); 1: unit intensity
  double rear_delay_s = 0;           ///< 0: rear wheel on the same road as the front
};

}  // namespace aftc
