// A recorded run directory (aftc-sim or `aftc-supervisor run`: report.json and one CSV per case)
// for the dashboard's replay: loaded and checked once, then decimated on request for any time
// range (zoom). Pure (no DDS, no HTTP).
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "decimator.hpp"

namespace aftc::supervisor::dashboard {

/// One case's recording: the plotted channels, per sample.
struct RecordedCase {
  std::string name;
  std::vector<double> t;                         ///< [s]
  std::vector<Sample> samples;                   ///< as the live stream (faults in N)
  std::vector<unsigned char> late;               ///< command late or missing
  bool has_round_trip = false;                   ///< the round trip came from stamps/<case>.csv
};

class RecordedRun {
 public:
  /// Reads DIR/report.json and every case's CSV; throws ConfigError naming the file, line and
  /// column of anything it cannot use.
  explicit RecordedRun(const std::string& dir);

  const std::string& dir() const { return dir_; }
  /// report.json as written.
  const nlohmann::json& report() const { return report_; }
  const std::map<std::string, RecordedCase>& cases() const { return cases_; }
  /// A case has the loop's round trip (a run over DDS, with its stage stamps).
  bool has_round_trip() const {
    for (const auto& [name, c] : cases_) {
      if (c.has_round_trip) return true;
    }
    return false;
  }
  /// The buckets of case `name` over [t0, t1] in about `points` buckets (t1 <= t0: the whole
  /// case). Returns false if there is no such case.
  bool decimate(const std::string& name, double t0, double t1, std::size_t points, nlohmann::json& out) const;

 private:
  std::string dir_;
  nlohmann::json report_;
  std::map<std::string, RecordedCase> cases_;
};

/// Reads one CSV of the recording layout (docs/operations.md, by column name); fault columns
/// (fault units) are converted to N with `fault_unit_n`.
RecordedCase read_case_csv(const std::string& path, const std::string& name, double fault_unit_n);

/// The loop's round trip of every sample of `c` from a run's stage stamps (stamps/<case>.csv of
/// `supervisor run`: command_received_ns - sample_stamp_ns; a late command's at its arrival, as
/// live), sample k at t = k / rate_hz. Throws ConfigError naming the file and line of a bad one.
void read_round_trip_csv(const std::string& path, double rate_hz, RecordedCase& c);

}  // namespace aftc::supervisor::dashboard
