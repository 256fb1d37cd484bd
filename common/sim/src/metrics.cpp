// Run metrics: RMS, peak, ISO 2631-1 Wk weighting (continuous response and digital filter),
// weighted RMS and VDV, fault-estimation error and detection delay.
#include "aftc/sim/metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace aftc {

namespace {

constexpr double kPi = 3.14159265358979323846;

using AnalogSection = Iso2631Section;

/// y[k] = b0 x[k] + b1 x[k-1] + b2 x[k-2] - a1 y[k-1] - a2 y[k-2] (transposed direct form II).
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
  double z1 = 0, z2 = 0;
  double step(double x) {
    const double y = b0 * x + z1;
    z1 = b1 * x - a1 * y + z2;
    z2 = b2 * x - a2 * y;
    return y;
  }
};

/// Bilinear transform s = K (z - 1)/(z + 1), K = 2 fs.
Biquad bilinear(const AnalogSection& s, double K) {
  const double K2 = K * K;
  const double n0 = s.b2 * K2 + s.b1 * K + s.b0, n1 = 2 * (s.b0 - s.b2 * K2), n2 = s.b2 * K2 - s.b1 * K + s.b0;
  const double d0 = s.a2 * K2 + s.a1 * K + s.a0, d1 = 2 * (s.a0 - s.a2 * K2), d2 = s.a2 * K2 - s.a1 * K + s.a0;
  Biquad q;
  q.b0 = n0 / d0;
  q.b1 = n1 / d0;
  q.b2 = n2 / d0;
  q.a1 = d1 / d0;
  q.a2 = d2 / d0;
  return q;
}

void require_same_size(std::size_t a, std::size_t b, const char* what) {
  if (a != b) {
    throw std::invalid_argument(std::string(what) + ": series of different lengths (" + std::to_string(a) +
                                " and " + std::to_string(b) + ")");
  }
}

}  // namespace

double rms(const std::vector<double>& x) {
  if (x.empty()) return 0.0;
  double sum = 0;
  for (double v : x) sum += v * v;
  return std::sqrt(sum / static_cast<double>(x.size()));
}

double peak_abs(const std::vector<double>& x) {
  double p = 0;
  for (double v : x) p = std::max(p, std::abs(v));
  return p;
}

std::vector<double> iso2631_wk_filter(const std::vector<double>& accel, double sample_rate_hz) {
  const double fs = sample_rate_hz;
  if (!std::isfinite(fs) || fs < 30.0) {
    throw std::invalid_argument("iso2631_wk_filter: sample_rate_hz = " + std::to_string(fs) +
                                ": must be >= 30 Hz (the 12.5 Hz transition must lie below Nyquist)");
  }
  const double K = 2.0 * fs;
  // Prewarping: every corner frequency w is mapped to K tan(w / K) so that the bilinear
  // transform puts it exactly at w. The 100 Hz band limit is left to the sampling itself when
  // it is not well below Nyquist (fs < 222 Hz).
  const bool with_low_pass = kIso2631BandLimitHighHz < 0.45 * fs;
  const auto warp = [K](double w) { return w < 0.45 * kPi * K ? K * std::tan(w / K) : w; };
  std::array<Biquad, 4> chain;  // default: identity
  const auto sections = iso2631_wk_sections_warped(warp);
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (i == 1 && !with_low_pass) continue;  // sections[1] is the low pass
    chain[i] = bilinear(sections[i], K);
  }
  std::vector<double> out(accel.size());
  for (std::size_t k = 0; k < accel.size(); ++k) {
    double y = accel[k];
    for (Biquad& q : chain) y = q.step(y);
    out[k] = y;
  }
  return out;
}

ComfortMetrics iso2631_comfort(const std::vector<double>& accel, double sample_rate_hz) {
  const std::vector<double> aw = iso2631_wk_filter(accel, sample_rate_hz);
  ComfortMetrics m;
  m.wk_rms = rms(aw);
  double sum4 = 0;
  for (double a : aw) sum4 += (a * a) * (a * a);
  m.vdv = std::pow(sum4 / sample_rate_hz, 0.25);
  return m;
}

FaultEstimationMetrics fault_estimation_metrics(const std::vector<double>& f_true,
                                                const std::vector<double>& f_estimate) {
  require_same_size(f_true.size(), f_estimate.size(), "fault_estimation_metrics");
  FaultEstimationMetrics m;
  std::vector<double> err(f_true.size());
  for (std::size_t k = 0; k < err.size(); ++k) {
    err[k] = f_estimate[k] - f_true[k];
    m.max_abs_error = std::max(m.max_abs_error, std::abs(err[k]));
  }
  m.rms_true = rms(f_true);
  m.rms_estimate = rms(f_estimate);
  m.rms_error = rms(err);
  m.error_percent_of_rms = m.rms_true > 0 ? 100.0 * m.rms_error / m.rms_true : 0.0;
  return m;
}

double detection_delay_s(const std::vector<double>& time_s, const std::vector<double>& f_true,
                         const std::vector<bool>& detected, double onset_threshold) {
  require_same_size(time_s.size(), f_true.size(), "detection_delay_s (time_s, f_true)");
  require_same_size(time_s.size(), detected.size(), "detection_delay_s (time_s, detected)");
  std::size_t onset = 0;
  while (onset < f_true.size() && !(std::abs(f_true[onset]) > onset_threshold)) ++onset;
  if (onset == f_true.size()) return -1.0;  // no fault
  for (std::size_t k = onset; k < detected.size(); ++k) {
    if (detected[k]) return time_s[k] - time_s[onset];
  }
  return -1.0;  // never detected
}

}  // namespace aftc
