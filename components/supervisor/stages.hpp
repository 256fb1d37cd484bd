// aftc-supervisor: where a step's time goes, from the stage stamps a recording carries
// (PlantTruth, idl/aftc.idl; docs/timing.md). Pure: no DDS, no clock.
//
// Per step k (CLOCK_MONOTONIC of one host, so only between components on the same host):
//   sample_to_controller    plant published sample k        -> the controller's listener had it
//   estimate_wait           the controller had sample k     -> it had estimate k too (lockstep waits for it)
//   controller_compute      it had both                     -> it published command k
//   command_to_plant        the controller published        -> the plant's listener had command k
//   plant_wakeup            the plant's listener had it     -> the plant began integrating step k
//   plant_integrate         the plant integrated step k (CVODE)
//   plant_publish           integration done                -> sample k+1 stamped (lockstep; truth k follows it)
//   step                    sample k published              -> sample k+1 published (lockstep)
//   observer_compute        the observer had sample and command k-1 -> it published estimate k
//   estimate_to_controller  the observer published estimate k -> the controller's listener had it
//   round_trip              sample k published              -> command k at the plant (every command that came,
//                                                              late ones too)
//   round_trip_applied      sample k published              -> the plant began the step with command k
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aftc/dds/topics.hpp"

namespace aftc::supervisor {

/// Percentiles of one stage [us].
struct StageSummary {
  std::size_t count = 0;
  double mean = 0, p50 = 0, p99 = 0, p999 = 0, max = 0;
};

/// The stages of a recorded case, and how its late commands compare with its round trips.
struct StageReport {
  std::map<std::string, StageSummary> stages;  ///< by the names above (a stage never stamped is absent)
  std::size_t commands_late = 0;         ///< truth: the plant held the previous command
  std::size_t round_trips_over_budget = 0; ///< realtime: commands that came after their budget's end, or never
  std::size_t commands_never_arrived = 0;  ///< realtime: late commands the plant never saw at all
  /// realtime: commands that came after their budget while the plant itself was late (its thread
  /// looked only after they came): applied, the plant's own miss. over budget = late + these.
  std::size_t applied_after_budget = 0;
};

/// Durations [ns in, us out] one at a time in memory fixed at construction (~58 kB): count, mean
/// and maximum exact; percentiles exact below 256 ns and within 1/256 of the value above (the
/// middle of a bucket 1/128 of an octave wide). Negative durations (stamps of different hosts'
/// clocks) are kept as such, in a map of their buckets.
class DurationHistogram {
 public:
  DurationHistogram();
  void add(long long ns);
  /// Percentile q: the value of rank round(q (count - 1)) in ascending order.
  StageSummary summary() const;

 private:
  static std::size_t index_of(unsigned long long magnitude_ns);
  static double middle_ns(std::size_t index);
  std::vector<std::uint64_t> positive_;          ///< counts of durations >= 0 by bucket index
  std::map<std::size_t, std::uint64_t> negative_; ///< counts of durations < 0 by the index of |d|
  std::size_t count_ = 0;
  double sum_ns_ = 0;
  long long max_ns_ = 0;
};

/// The stage report of a case, one truth sample at a time (samples in order of seq, each with
/// its successor when that is the next sample, else null). Bounded memory.
class StageAccumulator {
 public:
  void add(const aftc_msgs::PlantTruth& m, const aftc_msgs::PlantTruth* next);
  StageReport report() const;

 private:
  /// The stages above, in this order (their names: kStageNames in stages.cpp).
  enum Stage : std::size_t {
    kSampleToController, kEstimateWait, kControllerCompute, kCommandToPlant, kPlantWakeup, kPlantIntegrate,
    kPlantPublish, kStep, kObserverCompute, kEstimateToController, kRoundTrip, kRoundTripApplied, kStageCount
  };
  void add_stage(Stage stage, long long a, long long b);
  std::array<DurationHistogram, kStageCount> stages_;  ///< by Stage
  StageReport counts_;  ///< its counters (stages filled by report())
};

/// The stage stamps' CSV (docs/timing.md): its header, and the line of one truth sample.
std::string stamps_header();
std::string stamps_line(const aftc_msgs::PlantTruth& m);

/// {"stage": {"count", "mean", "p50", "p99", "p999", "max"}, ...} [us] with the late-command check.
nlohmann::ordered_json to_json(const StageReport& r);

}  // namespace aftc::supervisor
