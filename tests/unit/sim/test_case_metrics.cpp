// CaseMetricsAccumulator: the metrics of records added one at a time equal, to the bit, those
// the series functions (metrics.hpp) compute over the whole columns.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "aftc/sim/case_metrics.hpp"

namespace aftc {
namespace {

/// 3000 seeded random records at 1 kHz: a front fault from 1.0 s, detected at 1.2 s, the rear
/// isolated as a loss from 1.5 s and as stuck from 2.4 s.
std::vector<SimRecord> random_records() {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<SimRecord> out;
  for (int k = 0; k < 3000; ++k) {
    SimRecord r;
    r.t = k * 1e-3;
    r.truth.zs_ddot = g(rng);
    r.truth.phi_ddot = 0.3 * g(rng);
    r.truth.defl_f = 0.01 * g(rng);
    r.truth.defl_r = 0.01 * g(rng);
    r.truth.tire_load_f = 300 * g(rng);
    r.truth.tire_load_r = 300 * g(rng);
    r.u = {500 * g(rng), 500 * g(rng)};
    r.f_true = {k >= 1000 ? 1.0 + 0.1 * g(rng) : 0.0, 0.0};
    r.f_hat = {r.f_true[0] + 0.05 * g(rng), 0.01 * g(rng)};
    r.detected = k >= 1200;
    r.compensation_on = k >= 1300 && k % 3 != 0;
    r.limited = {k % 7 == 0, k % 11 == 0};
    if (k >= 1500 && k < 2400) r.isolation[1] = {IsolatedKind::Loss, 0.5 + 0.01 * g(rng), 0.0, 1.5};
    if (k >= 2400) r.isolation[1] = {IsolatedKind::Stuck, 1.0, -700 + g(rng), 2.4};
    out.push_back(r);
  }
  return out;
}

std::vector<double> column(const std::vector<SimRecord>& r, double (*get)(const SimRecord&)) {
  std::vector<double> v;
  for (const SimRecord& s : r) v.push_back(get(s));
  return v;
}

TEST(CaseMetricsAccumulator, EqualsTheSeriesFunctionsToTheBit) {
  const std::vector<SimRecord> r = random_records();
  CaseMetricsAccumulator acc(1000.0, {-1.0, 1.0});
  for (const SimRecord& s : r) acc.add(s);
  const CaseMetrics m = acc.result();
  EXPECT_EQ(acc.samples(), r.size());

  const auto zs = column(r, [](const SimRecord& s) { return s.truth.zs_ddot; });
  const auto ur = column(r, [](const SimRecord& s) { return s.u[1]; });
  const auto tl = column(r, [](const SimRecord& s) { return s.truth.tire_load_f; });
  EXPECT_EQ(m.rms.at("zs_ddot"), rms(zs));
  EXPECT_EQ(m.peak.at("zs_ddot"), peak_abs(zs));
  EXPECT_EQ(m.rms.at("u_r"), rms(ur));
  EXPECT_EQ(m.peak.at("tire_load_f"), peak_abs(tl));
  const ComfortMetrics comfort = iso2631_comfort(zs, 1000.0);
  EXPECT_EQ(m.comfort.wk_rms, comfort.wk_rms);
  EXPECT_EQ(m.comfort.vdv, comfort.vdv);

  const auto ff = column(r, [](const SimRecord& s) { return s.f_true[0]; });
  const auto fh = column(r, [](const SimRecord& s) { return s.f_hat[0]; });
  const FaultEstimationMetrics f = fault_estimation_metrics(ff, fh);
  EXPECT_EQ(m.fault_front.rms_true, f.rms_true);
  EXPECT_EQ(m.fault_front.rms_error, f.rms_error);
  EXPECT_EQ(m.fault_front.max_abs_error, f.max_abs_error);
  EXPECT_EQ(m.fault_front.error_percent_of_rms, f.error_percent_of_rms);
  std::vector<bool> detected;
  for (const SimRecord& s : r) detected.push_back(s.detected);
  EXPECT_EQ(m.detection_delay_s, detection_delay_s(column(r, [](const SimRecord& s) { return s.t; }), ff, detected, 1e-9));
  EXPECT_NEAR(m.detection_delay_s, 0.2, 1e-12);

  // The rear's isolation: loss held longest (900 samples against 600 stuck), its median
  // factor, from 1.5 s, 0.5 s after the onset at 1.0 s; none -> loss -> stuck: 2 changes.
  const IsolationSummary& rear = m.isolation[1];
  EXPECT_EQ(rear.kind, IsolatedKind::Loss);
  EXPECT_DOUBLE_EQ(rear.isolated_at_s, 1.5);
  EXPECT_NEAR(rear.delay_s, 0.5, 1e-12);
  EXPECT_EQ(rear.changes, 2);
  std::vector<double> factors;
  for (const SimRecord& s : r) {
    if (s.isolation[1].kind == IsolatedKind::Loss) factors.push_back(s.isolation[1].effectiveness);
  }
  std::sort(factors.begin(), factors.end());
  EXPECT_DOUBLE_EQ(rear.effectiveness, std::round(factors[factors.size() / 2] / 1e-4) * 1e-4);  // the median, to 1e-4
  EXPECT_NE(rear.effectiveness, factors[factors.size() / 2]);  // rounded indeed (a random value)
  EXPECT_EQ(m.isolation[0].kind, IsolatedKind::None);
  EXPECT_EQ(m.limited_samples[0], 429);  // k % 7 == 0 for k < 3000
  EXPECT_EQ(m.limited_samples[1], 273);

  // compute_case_metrics is this accumulator over the records.
  Scenario s;
  s.record_rate_hz = 1000.0;
  s.faults = {FaultEvent{}};
  s.faults[0].time_s = 1.0;
  s.faults[0].actuator = Actuator::Both;
  s.faults[0].kind = FaultKind::Offset;
  SimCase c;
  c.fault = true;
  const CaseMetrics whole = compute_case_metrics(r, s, c);
  EXPECT_EQ(whole.comfort.wk_rms, m.comfort.wk_rms);
  EXPECT_EQ(whole.isolation[1].effectiveness, rear.effectiveness);
  EXPECT_EQ(whole.isolation[1].delay_s, rear.delay_s);
}

TEST(CaseMetricsAccumulator, TheWkFilterOneSampleAtATimeIsTheSeriesFilter) {
  const auto zs = column(random_records(), [](const SimRecord& s) { return s.truth.zs_ddot; });
  for (double rate : {1000.0, 100.0}) {
    const std::vector<double> series = iso2631_wk_filter(zs, rate);
    Iso2631WkFilter filter(rate);
    for (std::size_t k = 0; k < zs.size(); ++k) ASSERT_EQ(filter.step(zs[k]), series[k]) << k << " at " << rate;
  }
  EXPECT_THROW(Iso2631WkFilter(20.0), std::invalid_argument);
  EXPECT_THROW(CaseMetricsAccumulator(20.0), std::invalid_argument);
}

TEST(CaseMetricsAccumulator, TheStuckForceIsTheMedianToACentinewtonInMemoryOfItsRange) {
  // An hour at 1 kHz stuck near -700 N: the median of the estimates rounded to 0.01 N, counted
  // per rounded value (at most 2001 of them here) instead of kept per sample.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-710.0, -690.0);
  CaseMetricsAccumulator acc(1000.0);
  for (int k = 0; k < 3600 * 1000; ++k) {
    SimRecord r;
    r.t = k * 1e-3;
    r.isolation[0] = {IsolatedKind::Stuck, 1.0, u(rng), 0.0};
    if (k % 100 == 0) r.isolation[0].stuck_force_n = std::nan("");  // no rank, not counted
    acc.add(r);
  }
  const IsolationSummary s = acc.result().isolation[0];
  EXPECT_EQ(s.kind, IsolatedKind::Stuck);
  EXPECT_NEAR(s.stuck_force_n, -700.0, 0.1);  // uniform on [-710, -690]: its median is -700
  EXPECT_DOUBLE_EQ(s.stuck_force_n, std::round(s.stuck_force_n / 1e-2) * 1e-2);
  EXPECT_EQ(s.effectiveness, 1.0);  // a loss was never isolated
}

}  // namespace
}  // namespace aftc
