// Shards of a batch study, for studies that outgrow one host. Run i of a sweep (expand_sweep's
// order) belongs to shard i mod N: a shard's runs depend only on K and N, and each run is computed
// alone from its own settings, so its report never depends on the split.
//
// A shard writes DIR/partial-summary.json: the study's identity (a fingerprint of scenario,
// sweep and gains), its shard K/N, and for each of its runs the name, the group, whether it
// completed and each case's metrics. merge_shards checks that the shards belong together and are
// complete, and puts the runs back in run order; summarize folds them into summary.json and
// summary.txt. A study on one host is summarized by the same fold over its own runs, so the
// merged summary is the single host's bit for bit (batch_summary.hpp).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "aftc/sim/batch_summary.hpp"

namespace aftc {

/// Shard `index` (0-based) of `count`.
struct Shard {
  std::size_t index = 0, count = 1;
};

/// @throws InvalidSetting (field shard) unless count >= 1 and index < count.
Shard make_shard(std::size_t index, std::size_t count);
/// "K/N".
std::string to_string(const Shard& s);
/// The run indices (0-based, increasing) of shard s of a study of `runs` runs.
std::vector<std::size_t> shard_runs(std::size_t runs, const Shard& s);

inline constexpr const char* kPartialSummaryFile = "partial-summary.json";

/// One run of a study as its summary sees it.
struct StudyRun {
  std::size_t index = 0;  ///< in the whole study
  std::string name, group;
  bool complete = false;  ///< its report was written (not cut short)
  RunMetrics metrics;     ///< complete runs only
};

/// A shard's part of a study (or, with shard 0/1, the whole study).
struct PartialSummary {
  std::string study_id;  ///< fingerprint(): scenario, sweep and gains
  std::string scenario;
  std::size_t runs = 0;  ///< of the whole study
  std::size_t cases_per_run = 0;
  nlohmann::ordered_json sweep;  ///< the sweep's lists, as summary.json shows them
  Shard shard;
  std::vector<StudyRun> entries;  ///< the shard's runs in run order
};

/// 16 hex digits (FNV-1a, 64 bits) of a text: a study's identity, not a security measure.
std::string fingerprint(const std::string& text);

nlohmann::ordered_json to_json(const PartialSummary& p);
/// @throws ConfigError naming `source` (the file), the field and the value.
PartialSummary partial_from_json(const nlohmann::ordered_json& j, const std::string& source);

/// Shards that do not make one complete study: every problem, one per line.
class MergeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The whole study (shard 0/1, every run in run order) from its shards, each with the directory
/// it came from. @throws MergeError naming shards of another study, duplicate and missing shards,
/// a shard that lists runs not its own, and the runs that did not complete.
PartialSummary merge_shards(const std::vector<std::pair<std::string, PartialSummary>>& shards);

/// summary.json and summary.txt of a study: functions of its runs' results only.
struct StudySummary {
  nlohmann::ordered_json json;
  std::string table;
  std::size_t complete_runs = 0;
};
/// Folds the complete runs of `study` in the order given.
StudySummary summarize(const PartialSummary& study);

}  // namespace aftc
