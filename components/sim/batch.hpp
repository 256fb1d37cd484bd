// aftc-sim's batch studies (--seeds, section sweep:): every run of the sweep, its cases spread
// over worker threads, each run's report.json in DIR/<run>/, and the statistics over the seeds in
// DIR/summary.json and DIR/summary.txt. Progress on stderr: a bar with ETA on a terminal, a
// line per tenth of the study otherwise.
#pragma once

#include <atomic>
#include <string>

#include "aftc/design/design.hpp"
#include "aftc/sim/sweep.hpp"

namespace aftc_sim {

struct BatchOptions {
  std::string out_dir;
  unsigned jobs = 1;  ///< worker threads
  bool csv = false;   ///< also each case's CSV in its run's directory
  bool json = false;  ///< summary.json on stdout instead of the table
};

/// Runs the study. Returns the exit code: 0, 1 (a case failed or a run could not be made),
/// 130 (stopped by `stop`: the runs complete by then are reported and summarized).
int run_batch(const aftc::Scenario& base, const aftc::SweepConfig& sweep, const aftc::DesignResult& design,
              const BatchOptions& options, const std::atomic<bool>& stop);

}  // namespace aftc_sim
