// aftc-sim: the single-process reference run. Runs a scenario's cases with the same cores the
// distributed components use and writes DIR/report.json, DIR/<case>.csv (1 kHz) and a table.
//
//   aftc-sim --scenario deploy/scenarios/<name>.yaml [--out DIR] [--json] [--gains FILE]
//            [--time-mode sampled|continuous]
//
// Exit codes: 0 ok, 2 bad usage or input file, 1 design or simulation failure, 130 interrupted
// (SIGINT/SIGTERM): the running cases stop at the next step, and what was simulated is written
// (CSVs, report.json with those cases' status "interrupted").
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <future>
#include <thread>
#include <iostream>

#include "aftc/config/config_error.hpp"
#include "aftc/design/design.hpp"
#include "aftc/design/gains_file.hpp"
#include "aftc/sim/run_report.hpp"
#include "aftc/sim/scenario.hpp"

namespace {
std::atomic<bool> g_stop{false};  // lock-free: safe to set from the handler
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_signal(int) { g_stop.store(true, std::memory_order_relaxed); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aftc-sim: single-process reference run of a scenario (plant, observer, controller cores)"};
  std::string scenario_path, out_dir, gains_path, time_mode;
  bool json = false;
  app.add_option("--scenario", scenario_path, "scenario YAML (deploy/scenarios/*.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "run directory (default: out/<scenario name>)");
  app.add_option("--gains", gains_path, "gains file from aftc-design (default: synthesize at start)")->check(CLI::ExistingFile);
  app.add_option("--time-mode", time_mode, "override the scenario's time mode")->check(CLI::IsMember({"sampled", "continuous"}));
  app.add_flag("--json", json, "print report.json on stdout instead of the table");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  aftc::Scenario scenario;
  aftc::DesignResult design;
  try {
    scenario = aftc::load_scenario(scenario_path);
    if (!time_mode.empty()) scenario.time_mode = time_mode == "continuous" ? aftc::TimeMode::Continuous : aftc::TimeMode::Sampled;
    design = gains_path.empty() ? aftc::design(scenario.vehicle) : aftc::load_gains_for(gains_path, scenario.vehicle);
  } catch (const aftc::ConfigError& e) {
    std::cerr << "aftc-sim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "aftc-sim: design failed: " << e.what() << "\n";
    return 1;
  }
  if (out_dir.empty()) out_dir = "out/" + scenario.name;
  try {
    std::filesystem::create_directories(out_dir);
  } catch (const std::exception& e) {
    std::cerr << "aftc-sim: error: cannot create run directory " << out_dir << ": " << e.what() << "\n";
    return 2;
  }

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<aftc::CaseResult> results;
  int rc = 0;
  try {
    // Cases are independent: run them on the available cores, in waves, results in case order.
    const std::size_t workers = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
    for (std::size_t first = 0; first < scenario.cases.size(); first += workers) {
      if (g_stop) break;
      std::vector<std::future<aftc::CaseResult>> wave;
      for (std::size_t i = first; i < std::min(first + workers, scenario.cases.size()); ++i) {
        wave.push_back(std::async(std::launch::async, [&, i] {
          aftc::CaseResult r = aftc::run_case(scenario, design, scenario.cases[i], &g_stop);
          aftc::write_case_csv(out_dir + "/" + r.sim_case.name + ".csv", r.records);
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
    std::size_t partial = 0;
    for (const auto& r : results) partial += r.interrupted ? 1 : 0;
    if (partial > 0 || results.size() < scenario.cases.size()) {
      std::cerr << "aftc-sim: interrupted; writing " << results.size() << " case(s) (" << partial
                << " cut short) of " << scenario.cases.size() << "\n";
      rc = 130;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto report = aftc::make_report(scenario, design, results, elapsed);
    aftc::write_file_atomically(out_dir + "/report.json", report.dump(2) + "\n");
    if (json) {
      std::cout << report.dump(2) << std::endl;
    } else {
      aftc::print_tables(std::cout, scenario, results);
      std::cout << "\n" << results.size() << " case(s) in " << elapsed << " s; run directory " << out_dir << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "aftc-sim: error: " << e.what() << "\n";
    return 1;
  }
  return rc;
}
