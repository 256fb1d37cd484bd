// A case's metrics (report.json's "rms", "peak", "comfort", "fault_estimation", detection,
// isolation, limited samples) computed one record at a time, so that a recording whose
// records are not kept (a long run over DDS) gets the same figures, to the bit, as one that
// keeps them (compute_case_metrics runs this over the records).
//
// Memory: bounded by the ranges of the values, not by the number of records: the isolation
// summary's median factor (loss) and stuck force (stuck) are counted per rounded value (1e-4 of
// the factor, 0.01 N), so the median reported is the exact median of the estimates rounded so.
#pragma once

#include <array>
#include <cstddef>
#include <map>

#include "aftc/sim/simulation.hpp"

namespace aftc {

class CaseMetricsAccumulator {
 public:
  /// record_rate_hz: the rate of the records (the Wk filter's); isolation_onset_s: per actuator
  /// the time of its first fault event [s] (< 0: none), the origin of the isolation delay.
  /// @throws std::invalid_argument if record_rate_hz < 30 Hz (the Wk filter).
  explicit CaseMetricsAccumulator(double record_rate_hz, std::array<double, 2> isolation_onset_s = {-1.0, -1.0});

  /// The accumulator of one case of a scenario: its record rate and each actuator's first
  /// fault event of the case (none for a fault-free case).
  static CaseMetricsAccumulator for_case(const Scenario& s, const SimCase& sim_case);

  /// The next record (records in time order).
  void add(const SimRecord& r);
  std::size_t samples() const { return n_; }
  /// The metrics of the records added so far (the isolation summaries included).
  CaseMetrics result() const;

 private:
  struct Series {  ///< RMS and peak of one signal
    double sum_squares = 0, peak = 0;
    void add(double v) {
      sum_squares += v * v;
      peak = std::max(peak, std::abs(v));
    }
  };
  struct FaultSeries {  ///< one actuator's fault and its estimate
    Series truth, estimate, error;
    double max_abs_error = 0;
  };
  /// The median of a series of values rounded to `step`, in memory bounded by their range.
  struct RoundedMedian {
    double step = 1;
    std::map<long long, long> count;  ///< by rounded value / step
    long n = 0;
    void add(double v);
    /// The value of rank n/2 (0-based) of the sorted series, rounded (0 if none).
    double median() const;
  };
  struct Isolation {  ///< one actuator's isolated kinds
    std::array<long, 4> samples{};
    std::array<double, 4> first_t{-1.0, -1.0, -1.0, -1.0};
    RoundedMedian factor{1e-4, {}, 0};   ///< the estimated factor while isolated as a loss
    RoundedMedian force{1e-2, {}, 0};    ///< the estimated force [N] while isolated as stuck
    IsolatedKind last = IsolatedKind::None;
    int changes = 0;
  };
  double rms_of(const Series& s) const;
  IsolationSummary summary(int i) const;

  double record_rate_hz_;
  std::array<double, 2> onset_s_;
  std::size_t n_ = 0;
  std::array<Series, 8> indicators_{};  ///< in the order of kIndicatorNames
  Iso2631WkFilter wk_;
  double wk_sum_squares_ = 0, wk_sum_fourth_ = 0;
  std::array<FaultSeries, 2> fault_{};
  double fault_onset_t_ = 0;
  bool fault_seen_ = false;
  double detection_delay_s_ = -1;
  std::size_t compensation_on_ = 0;
  std::array<long, 2> limited_{};
  std::array<Isolation, 2> isolation_{};
};

}  // namespace aftc
