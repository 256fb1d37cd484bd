// Metrics: RMS/peak, the digital ISO 2631-1 Wk filter against the continuous gain, VDV, fault
// estimation and detection delay.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "aftc/sim/metrics.hpp"

using namespace aftc;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> sine(double amplitude, double frequency_hz, double fs, double duration_s) {
  std::vector<double> x(static_cast<std::size_t>(std::lround(duration_s * fs)));
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = amplitude * std::sin(2 * kPi * frequency_hz * k / fs);
  return x;
}

/// Amplitude of the frequency_hz component of y over its last `window_s` seconds (a whole
/// number of periods), by projection on sin and cos.
double amplitude_at(const std::vector<double>& y, double frequency_hz, double fs, double window_s) {
  const std::size_t n = static_cast<std::size_t>(std::lround(window_s * fs));
  double s = 0, c = 0;
  for (std::size_t k = y.size() - n; k < y.size(); ++k) {
    s += y[k] * std::sin(2 * kPi * frequency_hz * k / fs);
    c += y[k] * std::cos(2 * kPi * frequency_hz * k / fs);
  }
  return 2.0 / n * std::hypot(s, c);
}

}  // namespace

TEST(Metrics, RmsAndPeak) {
  EXPECT_EQ(rms({}), 0.0);
  EXPECT_DOUBLE_EQ(rms({3.0, -4.0}), std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(rms({2.0, 2.0, 2.0}), 2.0);
  EXPECT_EQ(peak_abs({}), 0.0);
  EXPECT_EQ(peak_abs({1.0, -7.5, 3.0}), 7.5);
  const std::vector<double> s = sine(2.0, 5.0, 1000.0, 1.0);  // whole periods
  EXPECT_NEAR(rms(s), 2.0 / std::sqrt(2.0), 1e-12);
}

TEST(IsoWk, DigitalFilterReproducesTheContinuousGain) {
  const double fs = 1000.0;
  for (double f : {1.0, 4.0, 8.0, 16.0, 50.0}) {
    const std::vector<double> y = iso2631_wk_filter(sine(1.0, f, fs, 12.0), fs);
    ASSERT_EQ(y.size(), 12000u);
    const double gain = amplitude_at(y, f, fs, 4.0);  // steady state, 4 s = whole periods
    const double expected = std::abs(iso2631_wk_response(f));
    EXPECT_NEAR(gain, expected, 0.02 * expected) << "f = " << f << " Hz";
  }
  // the same at the header's minimum recommended rate
  const std::vector<double> y = iso2631_wk_filter(sine(1.0, 8.0, 400.0, 12.0), 400.0);
  EXPECT_NEAR(amplitude_at(y, 8.0, 400.0, 4.0), std::abs(iso2631_wk_response(8.0)), 0.02);
  EXPECT_TRUE(iso2631_wk_filter({}, 1000.0).empty());
  EXPECT_THROW(iso2631_wk_filter({1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(iso2631_wk_filter({1.0}, 20.0), std::invalid_argument);
}

TEST(IsoWk, ComfortRmsAndVdvOfASinusoid) {
  // a = A sin(2 pi f t): aw = |Wk(f)| A sin(...), rms = |Wk| A / sqrt 2,
  // VDV = (integral aw^4 dt)^(1/4) = |Wk| A (3 T / 8)^(1/4).
  const double fs = 1000.0, T = 60.0, A = 1.5, f = 8.0;
  const ComfortMetrics m = iso2631_comfort(sine(A, f, fs, T), fs);
  const double w = std::abs(iso2631_wk_response(f));
  EXPECT_NEAR(m.wk_rms, w * A / std::sqrt(2.0), 0.01 * w * A);
  EXPECT_NEAR(m.vdv, w * A * std::pow(3.0 * T / 8.0, 0.25), 0.01 * w * A * std::pow(3.0 * T / 8.0, 0.25));
  // linear: scaling the input scales both
  const ComfortMetrics m2 = iso2631_comfort(sine(2 * A, f, fs, T), fs);
  EXPECT_NEAR(m2.wk_rms, 2 * m.wk_rms, 1e-12);
  EXPECT_NEAR(m2.vdv, 2 * m.vdv, 1e-9);
  const ComfortMetrics none = iso2631_comfort({}, fs);
  EXPECT_EQ(none.wk_rms, 0.0);
  EXPECT_EQ(none.vdv, 0.0);
}

TEST(Metrics, FaultEstimation) {
  std::vector<double> f_true, f_hat;
  for (int k = 0; k < 1000; ++k) {
    const double v = k < 500 ? 0.01 * k : 0.01 * (1000 - k);
    f_true.push_back(v);
    f_hat.push_back(v + (k % 2 ? 0.1 : -0.1));
  }
  const FaultEstimationMetrics m = fault_estimation_metrics(f_true, f_hat);
  EXPECT_DOUBLE_EQ(m.rms_true, rms(f_true));
  EXPECT_DOUBLE_EQ(m.rms_estimate, rms(f_hat));
  EXPECT_NEAR(m.rms_error, 0.1, 1e-12);
  EXPECT_NEAR(m.max_abs_error, 0.1, 1e-12);
  EXPECT_NEAR(m.error_percent_of_rms, 100 * 0.1 / rms(f_true), 1e-9);

  const FaultEstimationMetrics no_fault = fault_estimation_metrics({0.0, 0.0}, {0.2, -0.2});
  EXPECT_EQ(no_fault.error_percent_of_rms, 0.0);
  EXPECT_NEAR(no_fault.rms_error, 0.2, 1e-15);
  EXPECT_THROW(fault_estimation_metrics({1.0}, {1.0, 2.0}), std::invalid_argument);
}

TEST(Metrics, DetectionDelay) {
  std::vector<double> t, f;
  std::vector<bool> detected;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(0.01 * k);
    f.push_back(k >= 30 ? 0.5 : 0.0);
    detected.push_back(k >= 42);
  }
  EXPECT_NEAR(detection_delay_s(t, f, detected, 0.1), 0.12, 1e-12);
  EXPECT_LT(detection_delay_s(t, f, detected, 0.6), 0.0);  // the fault never exceeds the threshold
  EXPECT_EQ(detection_delay_s(t, f, detected, 0.5), -1.0);  // strictly above the threshold
  std::vector<bool> never(t.size(), false);
  EXPECT_LT(detection_delay_s(t, f, never, 0.1), 0.0);
  std::vector<bool> early(t.size(), false);
  early[10] = true;  // a detection before the onset does not count ...
  early[35] = true;  // ... the first one at or after it does
  EXPECT_NEAR(detection_delay_s(t, f, early, 0.1), 0.05, 1e-12);
  std::vector<bool> always(t.size(), true);
  EXPECT_EQ(detection_delay_s(t, f, always, 0.1), 0.0);
  EXPECT_THROW(detection_delay_s(t, f, std::vector<bool>(3, true), 0.1), std::invalid_argument);
}
