// Road profiles zr(t) for the two wheels [m], precomputed over a run at construction (no
// allocation or randomness at run time), evaluated at any time by interpolation so that the
// plant's ODE solver can query them inside a step.
//
// Types:
//  - flat:    zr = 0.
//  - bump:    the paper's  zr(t) = Am/2 (1 - cos(2 pi v (t - t0) / L))  for t0 <= t <= t0 + L/v.
//  - random:  filtered white noise (paper eq. in section 4.1)
//               q' = -2 pi f0 q + 2 pi n0 sqrt(Gq(n0) v) w(t),  f0 = cutoff_per_m * v,
//             with Gq(n0) from the ISO 8608 class (A..H: 16e-6 * 4^k m^3, C = 256e-6) or given
//             explicitly; n0 = 0.1 1/m. Seeded (std::mt19937_64 + normal distribution), generated
//             on a fixed grid of dt = grid_step_s with the exact discretization of the filter.
//             w has a one-sided PSD of 1 (E[w(t)w(t')] = delta(t-t')/2), which makes the road's
//             one-sided spatial PSD ISO 8608's Gd(n) = Gq(n0) (n0/n)^2 (for n >> cutoff_per_m).
//             q(0) = 0; the grid covers [0, duration + rear delay] and its last value is held.
//  - csv:     a recorded profile: either time-based columns "t, zr_front, zr_rear" [s, m, m] or
//             distance-based "x, zr" [m, m] replayed at the speed: the front wheel is at x = v t
//             (rear from the same track). Optional header line (exactly those names), '#'
//             comment lines and blank lines are skipped, at least two rows, first column
//             strictly increasing. Linear interpolation between rows.
// Rear wheel: identical to the front (the paper) or delayed by (a + b)/v (a real car). A
// time-based csv always uses its own zr_rear column (rear_delayed is ignored for it).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aftc/model/road_spectrum.hpp"

namespace aftc {

struct RoadConfig {
  std::string type = "flat";      ///< flat | bump | random | csv
  double speed_m_s = 12.5;        ///< vehicle speed v [m/s] (paper bump: 45 km/h)
  // bump
  double bump_height_m = 0.1;     ///< Am
  double bump_length_m = 5.0;     ///< L
  double bump_start_s = 0.0;      ///< t0
  // random
  std::string iso_class = "C";    ///< A..H (ignored when roughness_gq_m3 > 0)
  double roughness_gq_m3 = 0.0;   ///< Gq(n0) [m^3]; 0: from iso_class
  double cutoff_per_m = 0.011;    ///< f0 / v [1/m]
  std::uint64_t seed = 1;
  /// Generation grid of the random road [s]. The default equals the 1 kHz loop period so that the
  /// kinks of the linear interpolation fall on step boundaries, where the plant restarts anyway.
  double grid_step_s = 1e-3;
  /// How the paper's "unit white noise" w(t) is read: "iso8608" (default: one-sided unit PSD, so
  /// the road has exactly its class's roughness Gd(n) = Gq (n0/n)^2) or "unit_intensity"
  /// (E[w(t) w(t')] = delta(t - t'), what randn/sqrt(dt) gives: twice the class's PSD).
  std::string white_noise = "iso8608";
  // csv
  std::string csv_path;
  /// Repeat the profile with period duration_s (for runs without an end, e.g. a live demo).
  bool repeat = false;
  // rear wheel
  bool rear_delayed = false;      ///< false: rear = front (paper); true: rear(t) = front(t - (a+b)/v)
  double wheelbase_m = 2.7;       ///< a + b, used when rear_delayed
};

/// ISO 8608 class roughness Gd(n0) [m^3] at n0 = 0.1 1/m (geometric mean of the class):
/// A 16e-6, B 64e-6, C 256e-6, D 1024e-6, E 4096e-6, F 16384e-6, G 65536e-6, H 262144e-6.
/// Throws std::invalid_argument for any other class name.
double iso8608_roughness(const std::string& iso_class);

/// The spectrum of a random road (type random) for the covariance analyses: its resolved
/// roughness, the white-noise convention and the rear delay (wheelbase / speed when
/// rear_delayed). Throws std::invalid_argument for another road type or a bad class.
RandomRoadSpectrum random_road_spectrum(const RoadConfig& config);

struct RoadSample {
  double front_m = 0;
  double rear_m = 0;
};

class RoadProfile {
 public:
  /// Builds the profile for [0, duration_s]. Throws std::invalid_argument (bad parameters) or
  /// ConfigError (csv file unreadable or malformed, naming file, line and value).
  RoadProfile(const RoadConfig& config, double duration_s);

  /// Road heights at time t [s] (0 before the profile starts and after it ends for bump/csv;
  /// random: linear interpolation on the grid). noexcept: usable from ODE right-hand sides.
  RoadSample at(double t) const noexcept;

  /// Times in [0, duration] where the profile has a kink or jump, sorted: bump start/end, csv
  /// first/last row, and their rear copies; for the solver.
  const std::vector<double>& breakpoints() const noexcept { return breakpoints_; }

  /// The first time after t + tol where the profile's interpolation has a kink that breakpoints()
  /// does not list (the random grid, every csv row, their rear copies; the wrap of a repeated
  /// profile); infinity if none. For the exact plant integrator, whose input must be affine
  /// between restarts. noexcept, no allocation.
  double next_kink_after(double t, double tol) const noexcept;

  const RoadConfig& config() const noexcept { return config_; }

 private:
  double front_at(double t) const noexcept;
  double front_kink_after(double t, double tol) const noexcept;
  std::vector<double> build_bump();  ///< checks the bump, returns its front breakpoints
  void build_random();               ///< the seeded grid of the random road
  std::vector<double> build_csv();   ///< reads the track, returns its front breakpoints
  /// Front breakpoints, their rear copies, within [0, duration], sorted and unique.
  void set_breakpoints(const std::vector<double>& front_breaks);
  RoadConfig config_;
  double duration_s_ = 0;
  double rear_delay_s_ = 0;
  // random and csv profiles: samples on a grid (uniform for random, given times for csv)
  std::vector<double> grid_t_;
  std::vector<double> grid_front_;
  std::vector<double> grid_rear_;  // csv with a separate rear column
  bool separate_rear_ = false;
  double grid_dt_ = 0;             // > 0 for a uniform grid
  std::vector<double> breakpoints_;
};

}  // namespace aftc
