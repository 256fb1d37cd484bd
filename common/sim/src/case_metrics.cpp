#include "aftc/sim/case_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace aftc {

CaseMetricsAccumulator::CaseMetricsAccumulator(double record_rate_hz, std::array<double, 2> isolation_onset_s)
    : record_rate_hz_(record_rate_hz), onset_s_(isolation_onset_s), wk_(record_rate_hz) {}

CaseMetricsAccumulator CaseMetricsAccumulator::for_case(const Scenario& s, const SimCase& sim_case) {
  std::array<double, 2> onset{-1.0, -1.0};
  if (sim_case.fault) {
    for (int i = 0; i < 2; ++i) {
      for (const FaultEvent& e : s.faults) {
        const bool on_i = e.actuator == Actuator::Both || static_cast<int>(e.actuator) == i;
        if (on_i && e.kind != FaultKind::Clear && (onset[i] < 0 || e.time_s < onset[i])) onset[i] = e.time_s;
      }
    }
  }
  return CaseMetricsAccumulator(s.record_rate_hz, onset);
}

void CaseMetricsAccumulator::add(const SimRecord& r) {
  const PlantTruth& s = r.truth;
  const std::array<double, 8> values = {s.zs_ddot, s.phi_ddot, s.defl_f, s.defl_r, s.tire_load_f, s.tire_load_r,
                                        r.u[0], r.u[1]};
  for (std::size_t k = 0; k < values.size(); ++k) indicators_[k].add(values[k]);
  const double aw = wk_.step(s.zs_ddot);
  wk_sum_squares_ += aw * aw;
  wk_sum_fourth_ += (aw * aw) * (aw * aw);
  for (int i = 0; i < 2; ++i) {
    FaultSeries& f = fault_[i];
    const double err = r.f_hat[i] - r.f_true[i];
    f.max_abs_error = std::max(f.max_abs_error, std::abs(err));
    f.truth.add(r.f_true[i]);
    f.estimate.add(r.f_hat[i]);
    f.error.add(err);
  }
  // Detection: from the first sample with a fault on either actuator to the first detection.
  if (!fault_seen_ && std::max(std::abs(r.f_true[0]), std::abs(r.f_true[1])) > 1e-9) {
    fault_seen_ = true;
    fault_onset_t_ = r.t;
  }
  if (fault_seen_ && detection_delay_s_ < 0 && r.detected) detection_delay_s_ = r.t - fault_onset_t_;
  compensation_on_ += r.compensation_on ? 1 : 0;
  for (int i = 0; i < 2; ++i) {
    limited_[i] += r.limited[i] ? 1 : 0;
    Isolation& iso = isolation_[i];
    const IsolatedKind k = r.isolation[i].kind;
    const int ki = static_cast<int>(k);
    ++iso.samples[ki];
    if (k != iso.last) ++iso.changes;
    iso.last = k;
    if (k == IsolatedKind::None) continue;
    if (iso.first_t[ki] < 0) iso.first_t[ki] = r.t;
    if (k == IsolatedKind::Loss) iso.factor.add(r.isolation[i].effectiveness);
    if (k == IsolatedKind::Stuck) iso.force.add(r.isolation[i].stuck_force_n);
  }
  ++n_;
}

void CaseMetricsAccumulator::RoundedMedian::add(double v) {
  if (!std::isfinite(v) || std::abs(v / step) > 9e15) return;  // no number (or none a count can hold): no rank
  ++count[std::llround(v / step)];
  ++n;
}

double CaseMetricsAccumulator::RoundedMedian::median() const {
  long below = 0;
  for (const auto& [key, k] : count) {
    below += k;
    if (below > n / 2) return static_cast<double>(key) * step;
  }
  return 0.0;
}

double CaseMetricsAccumulator::rms_of(const Series& s) const {
  return n_ == 0 ? 0.0 : std::sqrt(s.sum_squares / static_cast<double>(n_));
}

IsolationSummary CaseMetricsAccumulator::summary(int i) const {
  const Isolation& iso = isolation_[i];
  IsolationSummary out;
  out.changes = iso.changes;
  long best = 0;
  for (int k = 1; k < 4; ++k) {  // longest held; the later (more specific) kind wins a tie
    if (iso.samples[k] > 0 && iso.samples[k] >= best) {
      best = iso.samples[k];
      out.kind = static_cast<IsolatedKind>(k);
    }
  }
  if (out.kind == IsolatedKind::None) return out;
  const int ki = static_cast<int>(out.kind);
  out.isolated_at_s = iso.first_t[ki];
  if (out.kind == IsolatedKind::Loss) out.effectiveness = iso.factor.median();
  if (out.kind == IsolatedKind::Stuck) out.stuck_force_n = iso.force.median();
  if (onset_s_[i] >= 0) out.delay_s = out.isolated_at_s - onset_s_[i];
  return out;
}

CaseMetrics CaseMetricsAccumulator::result() const {
  CaseMetrics m;
  for (std::size_t k = 0; k < indicators_.size(); ++k) {
    m.rms[kIndicatorNames[k]] = rms_of(indicators_[k]);
    m.peak[kIndicatorNames[k]] = indicators_[k].peak;
  }
  m.comfort.wk_rms = n_ == 0 ? 0.0 : std::sqrt(wk_sum_squares_ / static_cast<double>(n_));
  m.comfort.vdv = std::pow(wk_sum_fourth_ / record_rate_hz_, 0.25);
  std::array<FaultEstimationMetrics*, 2> out = {&m.fault_front, &m.fault_rear};
  for (int i = 0; i < 2; ++i) {
    FaultEstimationMetrics& f = *out[i];
    f.rms_true = rms_of(fault_[i].truth);
    f.rms_estimate = rms_of(fault_[i].estimate);
    f.rms_error = rms_of(fault_[i].error);
    f.error_percent_of_rms = f.rms_true > 0 ? 100.0 * f.rms_error / f.rms_true : 0.0;
    f.max_abs_error = fault_[i].max_abs_error;
  }
  m.detection_delay_s = detection_delay_s_;
  m.compensation_on_fraction = n_ == 0 ? 0.0 : static_cast<double>(compensation_on_) / static_cast<double>(n_);
  m.limited_samples = limited_;
  for (int i = 0; i < 2; ++i) m.isolation[i] = summary(i);
  return m;
}

CaseMetrics compute_metrics(const std::vector<SimRecord>& records, double record_rate_hz) {
  CaseMetricsAccumulator acc(record_rate_hz);
  for (const SimRecord& r : records) acc.add(r);
  CaseMetrics m = acc.result();
  m.isolation = {};  // compute_case_metrics adds them, with their delays
  return m;
}

CaseMetrics compute_case_metrics(const std::vector<SimRecord>& records, const Scenario& s, const SimCase& sim_case) {
  CaseMetricsAccumulator acc = CaseMetricsAccumulator::for_case(s, sim_case);
  for (const SimRecord& r : records) acc.add(r);
  return acc.result();
}

}  // namespace aftc
