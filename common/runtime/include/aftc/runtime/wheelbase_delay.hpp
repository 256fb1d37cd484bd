// The wheelbase delay measured from the road (beyond the paper): the rear wheel meets the front
// wheel's road (a + b)/v later, so the rear road velocity estimate repeats the front's that many
// samples later. Exponentially weighted normalised cross-correlation over window_s:
//   rho(l) = C(l) / sqrt(Pf Pr),  C(l) = E[vr[k] vf[k - l]],  Pf = E[vf^2], Pr = E[vr^2]
// over the lags l of a search window (the believed delay +- a fraction), and at l = 0 (a road
// whose rear is the front at the same time, not a wheelbase track). Pure; noexcept and
// allocation-free after construction.
#pragma once

#include <vector>

namespace aftc {

struct DelayEstimate {
  bool found = false;     ///< a peak of rho >= min_correlation inside the window, above rho(0)
  bool same_time = false; ///< rho(0) >= min_correlation and above the window's peak
  double lag = 0;         ///< the peak's lag [samples], parabolic interpolation
  double peak = 0;        ///< rho at the peak
  double at_zero = 0;     ///< rho(0)
};

class WheelbaseDelayTracker {
 public:
  /// max_lag: the longest lag searched [samples]; window_s: the correlation's time constant.
  /// Throws std::invalid_argument for max_lag < 2 or a non-positive window or rate.
  WheelbaseDelayTracker(int max_lag, double window_s, double rate_hz);
  void reset() noexcept;
  /// Lags [lo, hi] searched from now on (clipped to 1 .. max_lag - 1); the correlations restart.
  void set_window(int lo, int hi) noexcept;
  /// One sample of the front and rear road velocity estimates [m/s].
  void update(double front, double rear) noexcept;
  /// The estimate from the samples so far, min_correlation in (0, 1).
  DelayEstimate estimate(double min_correlation) const noexcept;

 private:
  std::vector<double> front_;  // ring of front velocities
  std::vector<double> cross_;  // C(l), l = 0 .. max_lag
  long head_ = 0;
  long samples_ = 0;
  int lo_ = 0, hi_ = -1;
  double alpha_;
  double power_front_ = 0, power_rear_ = 0;
};

}  // namespace aftc
