// aftc-supervisor: the recording of one case run over DDS, one truth sample at a time.
//
// In : the plant's truth samples (PlantTruth, idl/aftc.idl) of the case, in order of seq (gaps
//      allowed: a sample lost for good is counted missing).
// Out: the case's CSV (aftc-sim's columns, SI units) and its stage stamps' CSV, both streamed to
//      disk as the samples come (a killed supervisor leaves a valid prefix); at the end the
//      case's metrics (report.json, the same to the bit as aftc-sim's for the same records), its
//      transport figures and its stage report.
// Memory: bounded (histograms, not samples), except one double per sample while an actuator is
//      isolated (CaseMetricsAccumulator) and the records themselves when asked to keep them
//      (run.mat is written from them).
// Pure: no DDS entity, no clock.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "aftc/dds/topics.hpp"
#include "aftc/runtime/latency_stats.hpp"
#include "aftc/sim/case_metrics.hpp"
#include "stages.hpp"

namespace aftc::supervisor {

/// Statistics of a recorded run over DDS.
struct TransportStats {
  std::size_t samples = 0;
  std::size_t late_commands = 0;       ///< plant held the previous command
  std::size_t missing_truth = 0;       ///< samples whose truth/command never arrived
  LatencySummary sensor_to_command_us; ///< controller stamp - sample stamp (same host)
  unsigned long long deadline_missed_reader = 0, deadline_missed_writer = 0;
};

/// One record of aftc-sim's kind from a truth sample (which carries the command it applied).
SimRecord to_record(const aftc_msgs::PlantTruth& truth, double fault_unit_n);

struct CaseRecorderOptions {
  std::string csv_path;      ///< the case's CSV (empty: none)
  std::string stamps_path;   ///< the stage stamps' CSV (empty: none)
  bool keep_records = false; ///< keep every record in memory (for run.mat)
  double fault_unit_n = 1;   ///< the design's fault unit M [N]
  std::size_t expected = 0;  ///< samples of the case (seq 0 .. expected-1)
};

/// What a finished recording gives.
struct CaseRecording {
  std::vector<SimRecord> records;  ///< only with keep_records
  CaseMetrics metrics;
  TransportStats stats;
  StageReport stages;
  std::optional<aftc_msgs::PlantTruth> last;  ///< the last truth sample (where a stall stands)
};

class CaseRecorder {
 public:
  /// Opens the CSVs (header written). @throws std::runtime_error if one cannot be written,
  /// std::invalid_argument if the scenario's record rate is below 30 Hz (the Wk filter).
  CaseRecorder(const Scenario& s, const SimCase& sim_case, CaseRecorderOptions options);
  ~CaseRecorder();
  CaseRecorder(const CaseRecorder&) = delete;
  CaseRecorder& operator=(const CaseRecorder&) = delete;

  /// The next truth sample (seq above the previous one's). False if a CSV write failed.
  bool add(const aftc_msgs::PlantTruth& m);
  /// Writes what is buffered to the files. False if a write failed.
  bool flush();
  /// Samples of the case (seq < expected) recorded so far.
  std::size_t samples() const { return metrics_.samples(); }
  /// Closes the files and returns the figures. @throws std::runtime_error if a write failed.
  CaseRecording finish();

 private:
  void account(const aftc_msgs::PlantTruth& m, const aftc_msgs::PlantTruth* next);
  CaseRecorderOptions options_;
  std::FILE* csv_ = nullptr;
  std::FILE* stamps_ = nullptr;
  std::vector<char> csv_buffer_, stamps_buffer_;  ///< their stdio buffers
  bool write_ok_ = true;
  CaseMetricsAccumulator metrics_;
  StageAccumulator stages_;
  DurationHistogram latency_;
  TransportStats stats_;
  std::vector<SimRecord> records_;
  std::optional<aftc_msgs::PlantTruth> pending_;  ///< the last sample, its stages waiting for its successor
};

}  // namespace aftc::supervisor
