#include "batch.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "aftc/config/config_error.hpp"
#include "aftc/design/gains_file.hpp"
#include "aftc/sim/batch_summary.hpp"
#include "aftc/sim/run_report.hpp"

namespace aftc_sim {

namespace {

using Clock = std::chrono::steady_clock;

/// One run of the study while it is computed: its cases fill in, the last one writes the report.
struct RunSlot {
  const aftc::SweepRun* run = nullptr;
  std::vector<aftc::CaseResult> cases;
  std::atomic<int> remaining{0};
  std::atomic<long long> compute_ns{0};
  std::size_t index = 0;  ///< in the whole study
  std::optional<nlohmann::ordered_json> report;  ///< set once written (complete runs only)
};

struct Study {
  const aftc::DesignResult& design;
  const BatchOptions& options;
  const std::atomic<bool>& stop;
  std::vector<aftc::SweepRun> runs;
  std::vector<RunSlot> slots;  ///< the runs of the shard
  std::size_t cases_per_run = 0;
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // error text and reports
  std::string error;

  Study(const aftc::DesignResult& d, const BatchOptions& o, const std::atomic<bool>& s) : design(d), options(o), stop(s) {}
  std::string dir(const RunSlot& slot) const { return options.out_dir + "/" + slot.run->name; }

  void finish_run(RunSlot& slot) {
    for (const auto& c : slot.cases) {
      if (c.interrupted) return;  // cut short: not a run of the study
    }
    auto report = aftc::make_report(slot.run->scenario, design, slot.cases, 1e-9 * slot.compute_ns.load());
    aftc::write_file_atomically(dir(slot) + "/report.json", report.dump(2) + "\n");
    std::lock_guard<std::mutex> lock(mutex);
    slot.report = std::move(report);
    slot.cases.clear();  // the records are not needed any more
    slot.cases.shrink_to_fit();
  }

  void work() {
    const std::size_t total = slots.size() * cases_per_run;
    for (std::size_t i = next++; i < total && !stop.load(std::memory_order_relaxed) && !failed; i = next++) {
      RunSlot& slot = slots[i / cases_per_run];
      const std::size_t c = i % cases_per_run;
      try {
        const auto t0 = Clock::now();
        const aftc::Scenario& s = slot.run->scenario;
        aftc::CaseResult r = aftc::run_case(s, design, s.cases[c], &stop);
        if (r.status != 0) failed_case = true;
        if (options.csv) aftc::write_case_csv(dir(slot) + "/" + r.sim_case.name + ".csv", r.records);
        slot.compute_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
        slot.cases[c] = std::move(r);
        if (--slot.remaining == 0) finish_run(slot);
        ++done;
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex);
        if (error.empty()) error = slot.run->name + ": " + e.what();
        failed = true;
      }
    }
  }
  std::atomic<bool> failed_case{false};
};

std::string duration_text(double s) {
  std::ostringstream o;
  if (s >= 90) {
    o << static_cast<long>(s / 60) << " min " << static_cast<long>(s) % 60 << " s";
  } else {
    o.precision(s < 10 ? 2 : 3);
    o << s << " s";
  }
  return o.str();
}

/// Waits for the workers, showing progress on stderr.
void show_progress(Study& study, std::vector<std::thread>& workers, std::size_t total) {
  const bool tty = isatty(STDERR_FILENO) == 1;
  const auto t0 = Clock::now();
  std::size_t shown_tenth = 0;
  auto line = [&](std::size_t done) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / done : 0.0;
    std::ostringstream o;
    o << done << "/" << total << " cases, " << static_cast<int>(100.0 * done / total) << " %, "
      << duration_text(elapsed) << " elapsed";
    if (done > 0 && done < total) o << ", ETA " << duration_text(eta);
    return o.str();
  };
  for (;;) {
    const std::size_t done = study.done.load();
    const bool finished = done >= total || study.failed || study.stop.load(std::memory_order_relaxed);
    if (tty) {
      const int width = 30, filled = static_cast<int>(width * done / total);
      std::cerr << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << line(done) << "   "
                << std::flush;
    } else if (done * 10 / total > shown_tenth || (finished && done * 10 / total >= shown_tenth && done == total)) {
      shown_tenth = done * 10 / total + (done == total ? 1 : 0);
      std::cerr << "aftc-sim: " << line(done) << "\n";
    }
    if (finished) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(tty ? 200 : 100));
  }
  for (auto& w : workers) w.join();
  if (tty) std::cerr << "\r[" << std::string(30, '#') << "] " << line(study.done.load()) << "\n";
}

nlohmann::ordered_json sweep_json(const aftc::SweepConfig& s) {
  nlohmann::ordered_json j;
  j["seeds"] = s.seeds;
  j["speeds_kmh"] = s.speeds_kmh;
  j["road_classes"] = s.road_classes;
  j["fault_scales"] = s.fault_scales;
  return j;
}


std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The study's part this process ran, in run order.
aftc::PartialSummary partial_summary(const aftc::Scenario& base, const aftc::SweepConfig& sweep, const Study& study) {
  aftc::PartialSummary p;
  p.study_id = study.options.study_id;
  p.scenario = base.name;
  p.runs = study.runs.size();
  p.cases_per_run = study.cases_per_run;
  p.sweep = sweep_json(sweep);
  p.shard = study.options.sharded ? study.options.shard : aftc::Shard{};
  for (const RunSlot& slot : study.slots) {
    aftc::StudyRun r;
    r.index = slot.index;
    r.name = slot.run->name;
    r.group = slot.run->group;
    r.complete = slot.report.has_value();
    if (r.complete) r.metrics = aftc::run_metrics(*slot.report);
    p.entries.push_back(std::move(r));
  }
  return p;
}

/// summary.json and summary.txt (atomically), and the JSON or the table on stdout.
void write_summary(const std::string& out_dir, const aftc::StudySummary& s, bool json) {
  aftc::write_file_atomically(out_dir + "/summary.json", s.json.dump(2) + "\n");
  aftc::write_file_atomically(out_dir + "/summary.txt", s.table);
  if (json) {
    std::cout << s.json.dump(2) << std::endl;
  } else {
    std::cout << s.table << "run directories and summary.json in " << out_dir << "\n";
  }
}

}  // namespace

std::string study_id(const aftc::Scenario& base, const aftc::SweepConfig& sweep, const aftc::DesignResult& design) {
  std::string text = read_text(base.source_path);
  text += "\n--vehicle--\n";
  if (!base.vehicle_path.empty()) text += read_text(base.vehicle_path);
  text += "\n--time mode--\n" + std::string(aftc::to_string(base.time_mode)) + "\n--sweep--\n" + sweep_json(sweep).dump() +
          "\n--gains--\n" + aftc::gains_to_string(design, "json");
  return aftc::fingerprint(text);
}

std::vector<std::string> run_names(const aftc::Scenario& base, const aftc::SweepConfig& sweep, const aftc::Shard& shard) {
  const std::vector<aftc::SweepRun> runs = aftc::expand_sweep(base, sweep);
  std::vector<std::string> names;
  for (std::size_t i : aftc::shard_runs(runs.size(), shard)) names.push_back(runs[i].name);
  return names;
}

int run_batch(const aftc::Scenario& base, const aftc::SweepConfig& sweep, const aftc::DesignResult& design,
              const BatchOptions& o, const std::atomic<bool>& stop) {
  Study study(design, o, stop);
  study.runs = aftc::expand_sweep(base, sweep);
  study.cases_per_run = base.cases.size();
  const std::vector<std::size_t> mine = aftc::shard_runs(study.runs.size(), o.sharded ? o.shard : aftc::Shard{});
  study.slots = std::vector<RunSlot>(mine.size());
  for (std::size_t i = 0; i < mine.size(); ++i) {
    RunSlot& slot = study.slots[i];
    slot.index = mine[i];
    slot.run = &study.runs[mine[i]];
    slot.cases.resize(study.cases_per_run);
    slot.remaining = static_cast<int>(study.cases_per_run);
    std::filesystem::create_directories(study.dir(slot));
  }
  const std::size_t total = study.slots.size() * study.cases_per_run;
  const unsigned jobs = std::max(1u, std::min<unsigned>(o.jobs, static_cast<unsigned>(std::max<std::size_t>(1, total))));
  std::cerr << "aftc-sim: study of " << study.runs.size() << " run(s) x " << study.cases_per_run << " case(s), ";
  if (o.sharded) std::cerr << "shard " << aftc::to_string(o.shard) << ": " << study.slots.size() << " run(s), ";
  std::cerr << jobs << " worker thread(s)\n";
  const auto t0 = Clock::now();
  std::vector<std::thread> workers;
  for (unsigned j = 0; j < jobs; ++j) workers.emplace_back([&study] { study.work(); });
  if (total > 0) show_progress(study, workers, total);
  for (auto& w : workers) {
    if (w.joinable()) w.join();
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  if (study.failed) {
    std::cerr << "aftc-sim: error: " << study.error << "\n";
    return 1;
  }
  const aftc::PartialSummary part = partial_summary(base, sweep, study);
  std::size_t complete = 0;
  for (const aftc::StudyRun& r : part.entries) complete += r.complete ? 1 : 0;
  if (o.sharded) {
    const std::string path = o.out_dir + "/" + aftc::kPartialSummaryFile;
    aftc::write_file_atomically(path, to_json(part).dump(1) + "\n");
    std::cout << "Shard " << aftc::to_string(o.shard) << " of study " << base.name << ": " << complete << " of "
              << part.entries.size() << " run(s) complete; partial summary " << path << "\n";
  } else {
    write_summary(o.out_dir, aftc::summarize(part), o.json);
  }
  // The timing apart from the summary, which depends on the runs' results alone.
  aftc::write_file_atomically(o.out_dir + "/timing.json",
                              nlohmann::ordered_json{{"worker_threads", jobs}, {"elapsed_s", elapsed}}.dump(2) + "\n");
  std::cerr << "aftc-sim: " << complete << " run(s) in " << duration_text(elapsed) << ", " << jobs << " worker thread(s)\n";
  if (complete < part.entries.size()) {
    std::cerr << "aftc-sim: interrupted; " << complete << " of " << part.entries.size() << " run(s) complete\n";
    return 130;
  }
  return study.failed_case ? 1 : 0;
}

int merge_study(const std::string& out_dir, const std::vector<std::string>& shard_dirs, bool json) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, aftc::PartialSummary>> shards;
  std::vector<std::string> unreadable;
  for (const std::string& dir : shard_dirs) {
    const std::string path = dir + "/" + aftc::kPartialSummaryFile;
    if (!fs::is_regular_file(path)) {
      unreadable.push_back(dir + ": no " + aftc::kPartialSummaryFile + " (the shard did not finish, or this is not a shard's directory)");
      continue;
    }
    try {
      shards.emplace_back(dir, aftc::partial_from_json(nlohmann::ordered_json::parse(read_text(path)), path));
    } catch (const nlohmann::json::exception& e) {
      unreadable.push_back(path + ": not JSON: " + e.what());
    } catch (const aftc::ConfigError& e) {
      unreadable.push_back(e.what());
    }
  }
  aftc::PartialSummary whole;
  std::string problems;
  for (const auto& u : unreadable) problems += u + "\n";
  try {
    whole = aftc::merge_shards(shards);
  } catch (const aftc::MergeError& e) {
    if (!shards.empty() || problems.empty()) problems += std::string(e.what()) + "\n";
  }
  if (!problems.empty()) {
    std::cerr << "aftc-sim merge: error: the shards do not make one complete study:\n" << problems;
    return 2;
  }
  try {
    fs::create_directories(out_dir);
    for (const auto& [dir, p] : shards) {
      for (const aftc::StudyRun& r : p.entries) {
        const fs::path link = fs::path(out_dir) / r.name;
        if (fs::is_symlink(link)) fs::remove(link);
        if (!fs::exists(link)) fs::create_directory_symlink(fs::absolute(fs::path(dir) / r.name), link);
      }
    }
    write_summary(out_dir, aftc::summarize(whole), json);
  } catch (const std::exception& e) {
    std::cerr << "aftc-sim merge: error: " << out_dir << ": " << e.what() << "\n";
    return 2;
  }
  std::cerr << "aftc-sim merge: " << shards.size() << " shard(s), " << whole.runs << " run(s) of study " << whole.study_id << "\n";
  return 0;
}

}  // namespace aftc_sim
