// aftc-sim's batch studies (--seeds, section sweep:): every run of the sweep, its cases spread
// over worker threads, each run's report.json in DIR/<run>/, and the statistics over the seeds in
// DIR/summary.json and DIR/summary.txt. Progress on stderr: a bar with ETA on a terminal, a
// line per tenth of the study otherwise.
//
// With a shard K/N (shard.hpp) only that shard's runs are run, and DIR/partial-summary.json takes
// the place of the summary; merge_study combines the shards' into DIR/summary.json and
// DIR/summary.txt, the files a single host writes for the whole study, byte for byte.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "aftc/design/design.hpp"
#include "aftc/sim/shard.hpp"
#include "aftc/sim/sweep.hpp"

namespace aftc_sim {

struct BatchOptions {
  std::string out_dir;
  unsigned jobs = 1;  ///< worker threads
  bool csv = false;   ///< also each case's CSV in its run's directory
  bool json = false;  ///< summary.json on stdout instead of the table
  bool sharded = false;  ///< run only `shard` and write its partial summary
  aftc::Shard shard;
  std::string study_id;  ///< study_id()
};

/// The study's identity: a fingerprint of the scenario file (and its vehicle file), the time
/// mode, the sweep and the gains. Shards of one study have the same.
std::string study_id(const aftc::Scenario& base, const aftc::SweepConfig& sweep, const aftc::DesignResult& design);

/// The names of the runs of a shard, in run order.
std::vector<std::string> run_names(const aftc::Scenario& base, const aftc::SweepConfig& sweep, const aftc::Shard& shard);

/// aftc-sim merge: reads SHARD_DIR/partial-summary.json of each directory, writes
/// out_dir/summary.json and summary.txt and links out_dir/<run> to the shards' run directories.
/// Returns 0, or 2 (shards that do not make one complete study, or an unreadable file: named on stderr).
int merge_study(const std::string& out_dir, const std::vector<std::string>& shard_dirs, bool json);

/// Runs the study. Returns the exit code: 0, 1 (a case failed or a run could not be made),
/// 130 (stopped by `stop`: the runs complete by then are reported and summarized).
int run_batch(const aftc::Scenario& base, const aftc::SweepConfig& sweep, const aftc::DesignResult& design,
              const BatchOptions& options, const std::atomic<bool>& stop);

}  // namespace aftc_sim
