// aftc-sim: the single-process reference run. Runs a scenario's cases with the same cores the
// distributed components use and writes DIR/report.json, DIR/<case>.csv (1 kHz) and a table.
//
//   aftc-sim --scenario deploy/scenarios/<name>.yaml [--out DIR] [--json] [--gains FILE]
//            [--time-mode sampled|continuous] [--seed N] [--format csv|mat|both]
//   aftc-sim --scenario S --seeds 1-100 [--jobs N] [--csv]     (a study; also a scenario's sweep:)
//   aftc-sim --scenario S --seeds 1-100 --shard K/N --out DIR   (shard K of N of a study)
//   aftc-sim merge --out DIR SHARD_DIR...                        (the shards' summary)
//
// --format: one CSV per case (default), one MAT file per run (DIR/run.mat, mat_recording.hpp) or both.
// A study (batch.hpp) runs every run of the sweep in parallel and writes DIR/<run>/report.json
// per run and DIR/summary.json, DIR/summary.txt: the statistics over the seeds. A shard writes
// DIR/partial-summary.json in place of the summary; merge combines the shards' into the summary
// one host writes for the whole study, byte for byte (shard.hpp).
//
// Exit codes: 0 ok, 2 bad usage or input file, 1 design or simulation failure, 130 interrupted
// (SIGINT/SIGTERM): the running cases stop at the next step, and what was simulated is written
// (CSVs or run.mat, report.json with those cases' status "interrupted").
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <future>
#include <thread>
#include <iostream>
#include <sstream>

#include "aftc/config/config_error.hpp"
#include "aftc/design/design.hpp"
#include "aftc/design/gains_file.hpp"
#include "aftc/sim/mat_recording.hpp"
#include "aftc/sim/run_report.hpp"
#include "aftc/sim/scenario.hpp"
#include "aftc/sim/sweep.hpp"
#include "batch.hpp"

namespace {
std::atomic<bool> g_stop{false};  // lock-free: safe to set from the handler
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_signal(int) { g_stop.store(true, std::memory_order_relaxed); }

struct SimOptions {
  std::string scenario_path, out_dir, gains_path, time_mode, seeds, format = "csv";
  long long seed = -1;
  unsigned jobs = 0;
  bool json = false, csv = false, list_runs = false, sharded = false;
  std::pair<std::size_t, std::size_t> shard{0, 1};  ///< --shard K/N
};

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

/// Runs the cases on the available cores, in waves, results in case order; each case's CSV (if
/// CSVs are written) is written as soon as it ends. Sets rc to 1 if a case failed.
std::vector<aftc::CaseResult> run_cases(const aftc::Scenario& scenario, const aftc::DesignResult& design,
                                        const SimOptions& o, int& rc) {
  const bool csv = aftc::writes_csv(aftc::parse_recording_format(o.format));
  std::vector<aftc::CaseResult> results;
  const std::size_t workers = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  for (std::size_t first = 0; first < scenario.cases.size(); first += workers) {
    if (g_stop) break;
    std::vector<std::future<aftc::CaseResult>> wave;
    for (std::size_t i = first; i < std::min(first + workers, scenario.cases.size()); ++i) {
      wave.push_back(std::async(std::launch::async, [&, i] {
        aftc::CaseResult r = aftc::run_case(scenario, design, scenario.cases[i], &g_stop);
        if (csv) aftc::write_case_csv(o.out_dir + "/" + r.sim_case.name + ".csv", r.records);
        return r;
      }));
    }
    // Printed once the first cases run: from here on a signal cuts them short.
    if (first == 0) {
      std::cerr << "aftc-sim: running " << scenario.cases.size() << " case(s), " << workers << " at a time\n";
    }
    for (auto& f : wave) {
      results.push_back(f.get());
      if (results.back().status != 0) rc = 1;
    }
  }
  return results;
}

/// The run's MAT file (a MATLAB 7.3 one said on stderr: Octave reads those only in part).
void write_mat(const std::string& path, const nlohmann::ordered_json& report, const std::vector<aftc::CaseResult>& results) {
  const aftc::MatWriteResult r = aftc::write_run_mat(path, report, results);
  if (r.mat73) {
    std::cerr << "aftc-sim: " << path << " written as MATLAB 7.3 (HDF5): a case's " << r.column_bytes
              << " bytes of columns exceed what a MATLAB 5 variable holds\n";
  }
}

/// run.mat and report.json (both atomically) and the table or the JSON on stdout.
void write_outputs(const SimOptions& o, const aftc::Scenario& scenario, const aftc::DesignResult& design,
                   const std::vector<aftc::CaseResult>& results, double elapsed_s) {
  const aftc::RecordingFormat format = aftc::parse_recording_format(o.format);
  auto report = aftc::make_report(scenario, design, results, elapsed_s);
  aftc::annotate_recordings(report, format, results);
  if (aftc::writes_mat(format)) write_mat(o.out_dir + "/" + aftc::kMatFileName, report, results);
  aftc::write_file_atomically(o.out_dir + "/report.json", report.dump(2) + "\n");
  if (o.json) {
    std::cout << report.dump(2) << std::endl;
  } else {
    aftc::print_tables(std::cout, scenario, results);
    std::cout << "\n" << results.size() << " case(s) in " << elapsed_s << " s; run directory " << o.out_dir << "\n";
  }
}

/// A Controller I given in discrete time runs only sampled, at its own rate.
void check_discrete_controller(const aftc::DesignResult& d, const aftc::Scenario& s, const SimOptions& o) {
  if (!d.K_discrete.given()) return;
  auto text = [](double v) {
    std::ostringstream s;
    s.precision(12);
    s << v;
    return s.str();
  };
  const std::string rate = text(d.K_discrete.rate_hz);
  if (s.time_mode == aftc::TimeMode::Continuous) {
    throw aftc::ConfigError(o.gains_path, "controller.time", "discrete",
                            "a discrete Controller I (" + rate + " Hz) cannot run in time mode continuous; use time mode sampled");
  }
  if (s.rate_hz != d.K_discrete.rate_hz) {
    throw aftc::ConfigError(o.scenario_path, "rate_hz", text(s.rate_hz),
                            "the Controller I of " + o.gains_path + " is discrete at " + rate + " Hz and runs only at that rate");
  }
}

std::vector<std::uint64_t> seeds_option(const std::string& text) {
  try {
    return aftc::parse_seed_list(text);
  } catch (const aftc::InvalidSetting& e) {
    throw aftc::ConfigError("--seeds", "seeds", text, e.reason());
  }
}

/// --shard and --list-runs are for studies; --shard's K below N.
void check_study_options(const aftc::Scenario& scenario, const SimOptions& o) {
  const std::string option = o.sharded ? "--shard" : "--list-runs";
  const std::string value = o.sharded ? std::to_string(o.shard.first) + "/" + std::to_string(o.shard.second) : "";
  if (scenario.sweep.empty()) {
    throw aftc::ConfigError(option, option.substr(2), value, "a study's option: give --seeds or a scenario with a sweep: section");
  }
  try {
    (void)aftc::make_shard(o.shard.first, o.shard.second);
  } catch (const aftc::InvalidSetting& e) {
    throw aftc::ConfigError("--shard", "shard", value, e.reason());
  }
}

/// A study (the scenario's sweep, or --seeds): every run in parallel, reports and the summary.
int run_study(const aftc::Scenario& scenario, const aftc::DesignResult& design, const SimOptions& o) {
  try {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    aftc_sim::BatchOptions b;
    b.out_dir = o.out_dir;
    b.jobs = o.jobs > 0 ? o.jobs : cores;
    b.csv = o.csv;
    b.json = o.json;
    b.sharded = o.sharded;
    if (b.sharded) b.shard = aftc::make_shard(o.shard.first, o.shard.second);
    b.study_id = aftc_sim::study_id(scenario, scenario.sweep, design);
    return aftc_sim::run_batch(scenario, scenario.sweep, design, b, g_stop);
  } catch (const std::exception& e) {
    std::cerr << "aftc-sim: error: " << e.what() << "\n";
    return 1;
  }
}

/// Loads the scenario (with the options' overrides) and the gains, checks a study's options;
/// --list-runs prints the runs. Returns the exit code to end with, or -1 to go on.
int load_inputs(const SimOptions& o, aftc::Scenario& scenario, aftc::DesignResult& design) {
  try {
    scenario = aftc::load_scenario(o.scenario_path);
    if (!o.time_mode.empty()) scenario.time_mode = o.time_mode == "continuous" ? aftc::TimeMode::Continuous : aftc::TimeMode::Sampled;
    aftc::check_plant_integrator(scenario);
    if (o.seed >= 0) {
      aftc::apply_seed(scenario, static_cast<std::uint64_t>(o.seed));
      scenario.sweep = {};  // one run
    }
    if (!o.seeds.empty()) scenario.sweep.seeds = seeds_option(o.seeds);
    if (!scenario.sweep.empty()) (void)aftc::expand_sweep(scenario, scenario.sweep);  // refuse a bad study now
    if (o.sharded || o.list_runs) check_study_options(scenario, o);
    design = o.gains_path.empty() ? aftc::design(scenario.vehicle) : aftc::load_gains_for(o.gains_path, scenario.vehicle);
    check_discrete_controller(design, scenario, o);
    if (o.list_runs) {  // after the checks of the gains: a campaign's submission validates everything
      const aftc::Shard s = aftc::make_shard(o.shard.first, o.shard.second);
      for (const std::string& name : aftc_sim::run_names(scenario, scenario.sweep, s)) std::cout << name << "\n";
      return 0;
    }
    return -1;
  } catch (const aftc::ConfigError& e) {
    std::cerr << "aftc-sim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "aftc-sim: design failed: " << e.what() << "\n";
    return 1;
  }
}

/// One run of the scenario's cases: the recordings, report.json and the table. Exit code.
int run_single(const aftc::Scenario& scenario, const aftc::DesignResult& design, const SimOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  int rc = 0;
  try {
    const std::vector<aftc::CaseResult> results = run_cases(scenario, design, o, rc);
    std::size_t partial = 0;
    for (const auto& r : results) partial += r.interrupted ? 1 : 0;
    if (partial > 0 || results.size() < scenario.cases.size()) {
      std::cerr << "aftc-sim: interrupted; writing " << results.size() << " case(s) (" << partial
                << " cut short) of " << scenario.cases.size() << "\n";
      rc = 130;
    }
    write_outputs(o, scenario, design, results, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  } catch (const std::exception& e) {
    std::cerr << "aftc-sim: error: " << e.what() << "\n";
    return 1;
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aftc-sim: single-process reference run of a scenario (plant, observer, controller cores)"};
  SimOptions o;
  app.add_option("--scenario", o.scenario_path, "scenario YAML (deploy/scenarios/*.yaml); required but for merge")->check(CLI::ExistingFile);
  app.add_option("--out", o.out_dir, "run directory (default: out/<scenario name>)");
  app.add_option("--gains", o.gains_path, "gains file from aftc-design (default: synthesize at start)")->check(CLI::ExistingFile);
  app.add_option("--time-mode", o.time_mode, "override the scenario's time mode")->check(CLI::IsMember({"sampled", "continuous"}));
  app.add_option("--format", o.format, "recordings: one CSV per case, one MAT file per run (run.mat) or both")
      ->check(CLI::IsMember(aftc::kRecordingFormatNames));
  app.add_flag("--json", o.json, "print report.json (a study: summary.json) on stdout instead of the table");
  app.add_option("--seed", o.seed, "run once with this seed (the scenario's and its random road's)")->check(CLI::Range(0LL, 2147483647LL));
  auto* seeds = app.add_option("--seeds", o.seeds, "a study over these seeds: 1-100, or 1,4,9-12 (replaces sweep.seeds)");
  app.add_option("--jobs", o.jobs, "a study's worker threads (default: every core)")->check(CLI::Range(1u, 1024u));
  app.add_flag("--csv", o.csv, "a study: write each case's CSV too (default: only the reports)");
  auto* shard = app.add_option("--shard", o.shard, "a study: run only shard K of N (K = 0..N-1) and write its partial summary")
                   ->delimiter('/')
                   ->type_name("K/N");
  app.add_flag("--list-runs", o.list_runs, "a study: check the inputs, print the names of its runs (of --shard's) and exit");
  seeds->excludes(app.get_option("--seed"));
  shard->excludes(app.get_option("--seed"));
  std::string merge_out;
  std::vector<std::string> merge_dirs;
  auto* merge = app.add_subcommand("merge", "combine the partial summaries of a study's shards into its summary");
  merge->add_option("--out", merge_out, "directory of the merged summary (summary.json, summary.txt)")->required();
  merge->add_option("shard_dirs", merge_dirs, "every shard's --out directory")->required();
  merge->add_flag("--json", o.json, "print summary.json on stdout instead of the table");
  try {
    app.parse(argc, argv);
    if (!merge->parsed() && o.scenario_path.empty()) throw CLI::RequiredError("--scenario");
    o.sharded = shard->count() > 0;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  install_signal_handlers();
  if (merge->parsed()) return aftc_sim::merge_study(merge_out, merge_dirs, o.json);

  aftc::Scenario scenario;
  aftc::DesignResult design;
  if (const int rc = load_inputs(o, scenario, design); rc >= 0) return rc;
  if (!scenario.sweep.empty() && o.format != "csv") {
    std::cerr << "aftc-sim: error: --format " << o.format
              << ": a study writes each run's report.json (and with --csv its CSVs), not MAT files\n";
    return 2;
  }
  if (o.out_dir.empty()) o.out_dir = "out/" + scenario.name;
  try {
    std::filesystem::create_directories(o.out_dir);
  } catch (const std::exception& e) {
    std::cerr << "aftc-sim: error: cannot create run directory " << o.out_dir << ": " << e.what() << "\n";
    return 2;
  }

  if (!scenario.sweep.empty()) return run_study(scenario, design, o);
  return run_single(scenario, design, o);
}
