// Statistics of a batch study over its runs: per group (the sweep's values but the seed), case
// and metric the number of runs, mean, standard deviation (n - 1), min, max and the 95 %
// confidence interval of the mean (Student's t). As JSON and as a table.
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

/// The statistics of the values (n = 0: all zero).
Statistics statistics(const std::vector<double>& values);

/// Two-sided 95 % quantile of Student's t with dof degrees of freedom (>= 1): table values up to
/// 30, beyond that the Cornish-Fisher expansion around the normal quantile (error < 1e-4).
double student_t_975(std::size_t dof);

/// A case's metrics from its report.json entry: rms.*, peak.*, comfort.*,
/// fault_estimation.{front,rear}.*, compensation_on_fraction, and detection_delay_s when the
/// fault was detected (>= 0). Cases whose status is not "ok" give none.
std::map<std::string, double> case_metrics(const nlohmann::ordered_json& report_case);

/// Collects per group, case and metric the values of the runs' reports.
class BatchSummary {
 public:
  /// Adds one run's report.json (its cases) to a group.
  void add_run(const std::string& group, const nlohmann::ordered_json& report);
  /// {"groups": [{"name", "runs", "failed_cases", "cases": {case: {metric: {n, mean, sd, min, max, ci95}}}}]}
  nlohmann::ordered_json to_json() const;
  /// The RMS indicators and the comfort figures per group and case: mean, sd, 95 % interval, min, max.
  void print_table(std::ostream& out) const;

 private:
  struct Group {
    std::size_t runs = 0;
    std::size_t failed_cases = 0;
    std::vector<std::string> case_order;
    std::map<std::string, std::map<std::string, std::vector<double>>> values;  // case -> metric -> runs
  };
  std::vector<std::string> order_;
  std::map<std::string, Group> groups_;
};

}  // namespace aftc
