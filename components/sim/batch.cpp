#include "batch.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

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
  std::optional<nlohmann::ordered_json> report;  ///< set once written (complete runs only)
};

struct Study {
  const aftc::DesignResult& design;
  const BatchOptions& options;
  const std::atomic<bool>& stop;
  std::vector<aftc::SweepRun> runs;
  std::vector<RunSlot> slots;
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

}  // namespace

int run_batch(const aftc::Scenario& base, const aftc::SweepConfig& sweep, const aftc::DesignResult& design,
              const BatchOptions& o, const std::atomic<bool>& stop) {
  Study study(design, o, stop);
  study.runs = aftc::expand_sweep(base, sweep);
  study.cases_per_run = base.cases.size();
  study.slots = std::vector<RunSlot>(study.runs.size());
  for (std::size_t i = 0; i < study.runs.size(); ++i) {
    RunSlot& slot = study.slots[i];
    slot.run = &study.runs[i];
    slot.cases.resize(study.cases_per_run);
    slot.remaining = static_cast<int>(study.cases_per_run);
    std::filesystem::create_directories(study.dir(slot));
  }
  const std::size_t total = study.slots.size() * study.cases_per_run;
  const unsigned jobs = std::max(1u, std::min<unsigned>(o.jobs, static_cast<unsigned>(total)));
  std::cerr << "aftc-sim: study of " << study.runs.size() << " run(s) x " << study.cases_per_run << " case(s), " << jobs
            << " worker thread(s)\n";
  const auto t0 = Clock::now();
  std::vector<std::thread> workers;
  for (unsigned j = 0; j < jobs; ++j) workers.emplace_back([&study] { study.work(); });
  show_progress(study, workers, total);
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  if (study.failed) {
    std::cerr << "aftc-sim: error: " << study.error << "\n";
    return 1;
  }
  aftc::BatchSummary summary;
  std::size_t complete = 0;
  for (const RunSlot& slot : study.slots) {
    if (!slot.report) continue;
    summary.add_run(slot.run->group, *slot.report);
    ++complete;
  }
  nlohmann::ordered_json j;
  j["scenario"] = base.name;
  j["runs"] = study.runs.size();
  j["complete_runs"] = complete;
  j["sweep"] = sweep_json(sweep);
  j["run_directories"] = nlohmann::ordered_json::array();
  for (const RunSlot& slot : study.slots) {
    if (slot.report) j["run_directories"].push_back(slot.run->name);
  }
  j["groups"] = summary.to_json()["groups"];
  j["worker_threads"] = jobs;
  j["elapsed_s"] = elapsed;
  aftc::write_file_atomically(o.out_dir + "/summary.json", j.dump(2) + "\n");
  std::ostringstream table;
  table << "Study " << base.name << ": " << complete << " of " << study.runs.size() << " run(s) complete, "
        << study.cases_per_run << " case(s) each, " << jobs << " worker thread(s), " << duration_text(elapsed) << "\n\n";
  summary.print_table(table);
  aftc::write_file_atomically(o.out_dir + "/summary.txt", table.str());
  if (o.json) {
    std::cout << j.dump(2) << std::endl;
  } else {
    std::cout << table.str() << "run directories and summary.json in " << o.out_dir << "\n";
  }
  if (complete < study.runs.size()) {
    std::cerr << "aftc-sim: interrupted; " << complete << " of " << study.runs.size() << " run(s) complete\n";
    return 130;
  }
  return study.failed_case ? 1 : 0;
}

}  // namespace aftc_sim
