// Statistics of a batch study over its runs: per group (the sweep's values but the seed), case
// and metric the number of runs, mean, standard deviation (n - 1), min, max and the 95 %
// confidence interval of the mean (Student's t). As JSON and as a table.
//
// Every statistic is a fold, in run order, of one accumulator per run (count, sum, sum of squared
// deviations by Chan, Golub and LeVeque's pairwise update, min, max): a study on one host and the
// merge of its shards (shard.hpp) run the same fold over the same values in the same order, so
// their summaries are equal bit for bit however the runs were split.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace aftc {

struct Statistics {
  std::size_t n = 0;
  double mean = 0, sd = 0, min = 0, max = 0;
  double ci_low = 0, ci_high = 0;  ///< 95 % interval of the mean; equal to the mean for n < 2
};

/// Count, sum, sum of squared deviations from the mean (m2), min and max of some values.
struct Accumulator {
  std::size_t n = 0;
  double sum = 0, m2 = 0, min = 0, max = 0;
  /// One value.
  static Accumulator of(double x);
  /// Adds the values of b (Chan et al.: m2 += m2_b + d^2 n n_b / (n + n_b), d the difference of the means).
  void combine(const Accumulator& b);
  /// n, mean = sum / n, sd = sqrt(m2 / (n - 1)), min, max and the 95 % interval.
  Statistics statistics() const;
};

/// The statistics of the values (n = 0: all zero): the fold of Accumulator::of over them in order.
Statistics statistics(const std::vector<double>& values);

/// Two-sided 95 % quantile of Student's t with dof degrees of freedom (>= 1): table values up to
/// 30, beyond that the Cornish-Fisher expansion around the normal quantile (error < 1e-4).
double student_t_975(std::size_t dof);

/// A case's metrics from its report.json entry: rms.*, peak.*, comfort.*,
/// fault_estimation.{front,rear}.*, compensation_on_fraction, and detection_delay_s when the
/// fault was detected (>= 0). Cases whose status is not "ok" give none.
std::map<std::string, double> case_metrics(const nlohmann::ordered_json& report_case);

/// A run's cases in report order, each with its metrics (none: the case failed).
using RunMetrics = std::vector<std::pair<std::string, std::map<std::string, double>>>;
/// The metrics of each case of a run's report.json.
RunMetrics run_metrics(const nlohmann::ordered_json& report);

/// Collects per group, case and metric the values of the runs' reports.
class BatchSummary {
 public:
  /// Adds one run's report.json (its cases) to a group.
  void add_run(const std::string& group, const nlohmann::ordered_json& report);
  /// Adds one run's metrics to a group (add_run is add(group, run_metrics(report))).
  void add(const std::string& group, const RunMetrics& run);
  /// {"groups": [{"name", "runs", "failed_cases", "cases": {case: {metric: {n, mean, sd, min, max, ci95}}}}]}
  nlohmann::ordered_json to_json() const;
  /// The RMS indicators and the comfort figures per group and case: mean, sd, 95 % interval, min, max.
  void print_table(std::ostream& out) const;

 private:
  struct Group {
    std::size_t runs = 0;
    std::size_t failed_cases = 0;
    std::vector<std::string> case_order;
    std::map<std::string, std::map<std::string, Accumulator>> values;  // case -> metric -> the runs
  };
  std::vector<std::string> order_;
  std::map<std::string, Group> groups_;
};

}  // namespace aftc
