// Performance metrics of a run: RMS, peak, ISO 2631-1 frequency weighting Wk with its
// weighted RMS and vibration dose value, fault-estimation error and detection delay.
#pragma once

#include <array>
#include <complex>
#include <vector>

#include "aftc/model/iso2631.hpp"

namespace aftc {

/// sqrt(mean(x^2)) over all samples (the paper's RMS, section 4.2); 0 for an empty series.
double rms(const std::vector<double>& x);
/// max |x|.
double peak_abs(const std::vector<double>& x);

/// Filters a uniformly sampled acceleration [m/s^2] with Wk (exact/bilinear discretization
/// with prewarping, state kept in the filter; sample_rate_hz >= 400 for accuracy).
/// Implementation: the four second-order sections, each corner frequency prewarped, bilinear
/// transform, zero initial state. Throws std::invalid_argument if sample_rate_hz < 30 Hz; below
/// 222 Hz the 100 Hz band limit is left to the sampling.
std::vector<double> iso2631_wk_filter(const std::vector<double>& accel, double sample_rate_hz);

/// The same filter one sample at a time (iso2631_wk_filter runs it over a series): for
/// recordings whose samples are not kept. Throws std::invalid_argument if sample_rate_hz < 30 Hz.
class Iso2631WkFilter {
 public:
  explicit Iso2631WkFilter(double sample_rate_hz);
  /// The weighted acceleration of the next sample [m/s^2].
  double step(double accel) noexcept;

 private:
  struct Section {
    double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;  ///< normalized coefficients (identity: b0 = 1)
    double z1 = 0, z2 = 0;                          ///< transposed direct form II state
  };
  std::array<Section, 4> chain_{};
};

/// Wk-weighted RMS [m/s^2] and vibration dose value VDV = (integral aw^4 dt)^(1/4) [m/s^1.75].
struct ComfortMetrics {
  double wk_rms = 0;
  double vdv = 0;
};
ComfortMetrics iso2631_comfort(const std::vector<double>& accel, double sample_rate_hz);

/// Fault estimation quality for one actuator (series sampled alike; std::invalid_argument if
/// the lengths differ). Error = estimate - true.
struct FaultEstimationMetrics {
  double rms_true = 0;
  double rms_estimate = 0;
  double rms_error = 0;
  double error_percent_of_rms = 0;  ///< 100 rms_error / rms_true (0 if no fault)
  double max_abs_error = 0;
};
FaultEstimationMetrics fault_estimation_metrics(const std::vector<double>& f_true,
                                                const std::vector<double>& f_estimate);

/// Time from fault onset (first sample with |f_true| > onset_threshold) to the first sample
/// at or after it where `detected` is true; negative (-1) if never detected (or no fault).
/// std::invalid_argument if the three series differ in length.
double detection_delay_s(const std::vector<double>& time_s, const std::vector<double>& f_true,
                         const std::vector<bool>& detected, double onset_threshold);

}  // namespace aftc
