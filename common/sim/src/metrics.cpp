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

Iso2631WkFilter::Iso2631WkFilter(double sample_rate_hz) {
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
  const auto sections = iso2631_wk_sections_warped(warp);
  for (std::size_t i = 0; i < chain_.size(); ++i) {
    if (i == 1 && !with_low_pass) continue;  // sections[1] is the low pass; identity stays
    // Bilinear transform s = K (z - 1)/(z + 1), K = 2 fs.
    const Iso2631Section& a = sections[i];
    const double K2 = K * K;
    const double n0 = a.b2 * K2 + a.b1 * K + a.b0, n1 = 2 * (a.b0 - a.b2 * K2), n2 = a.b2 * K2 - a.b1 * K + a.b0;
    const double d0 = a.a2 * K2 + a.a1 * K + a.a0, d1 = 2 * (a.a0 - a.a2 * K2), d2 = a.a2 * K2 - a.a1 * K + a.a0;
    chain_[i] = Section{n0 / d0, n1 / d0, n2 / d0, d1 / d0, d2 / d0, 0, 0};
  }
}

double Iso2631WkFilter::step(double x) noexcept {
  // y[k] = b0 x[k] + b1 x[k-1] + b2 x[k-2] - a1 y[k-1] - a2 y[k-2] (transposed direct form II).
  for (Section& q : chain_) {
    const double y = q.b0 * x + q.z1;
    q.z1 = q.b1 * x - q.a1 * y + q.z2;
    q.z2 = q.b2 * x - q.a2 * y;
    x = y;
  }
  return x;
}

std::vector<double> iso2631_wk_filter(const std::vector<double>& accel, double sample_rate_hz) {
  Iso2631WkFilter filter(sample_rate_hz);
  std::vector<double> out(accel.size());
  for (std::size_t k = 0; k < accel.size(); ++k) out[k] = filter.step(accel[k]);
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
