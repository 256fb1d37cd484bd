// aftc-design: synthesizes Controller I (the paper's weighted H-infinity problem by SLICOT SB10FD
// + verified gamma bisection, or the ISO comfort design by H2/SB10HD or H-infinity, chosen by
// design.controller.method) and the fault observer (Theorem 1: Riccati H-infinity filter or DSDP
// LMI) for a vehicle, verifies both, prints a design report and writes a gains file.
//
//   aftc-design [--config vehicle.yaml] [--rate HZ] [--out gains.yaml|gains.json] [--json]
//   aftc-design --compare --out DIR [--config vehicle.yaml] [--duration S] [--seed N] [--json]
//   aftc-design --controller-file K.yaml [--observer-file L.yaml] [--config ...] [--rate HZ] [--out ...]
//   aftc-design ... [--export-controller K.yaml] [--export-observer L.yaml]
//
// --compare designs passive, the paper's Controller I and the ISO designs (iso_h2, iso_hinf) for
// the vehicle of --config, and writes DIR/compare.json (table, exact covariance figures,
// robustness) and DIR/frequency_response.csv (|zs''/zr|); docs/plot_compare.py plots it.
//
// Exit codes: 0 design verified, 2 bad usage or input file, 1 design failed verification,
// 130 --compare interrupted by SIGINT/SIGTERM (the running simulation stops at its next step;
// nothing is written). A user's file refused (bad field, unstable loop) exits 2.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "aftc/config/config_error.hpp"
#include "aftc/design/design.hpp"
#include "aftc/design/gains_file.hpp"
#include "compare.hpp"
#include "report.hpp"
#include "user.hpp"

namespace {

std::atomic<bool> g_stop{false};  // lock-free: safe to set from the handler
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_signal(int) { g_stop.store(true, std::memory_order_relaxed); }

int compare_main(const aftc::VehicleConfig& config, CompareOptions& options, const std::string& out_path, bool json) {
  if (out_path.empty()) {
    std::fprintf(stderr, "aftc-design: error: --compare needs --out DIR\n");
    return 2;
  }
  options.out_dir = out_path;
  options.json = json;
  // A minute of simulations: SIGINT/SIGTERM stop them cleanly (exit 130).
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  options.stop = &g_stop;
  return run_compare(config, options);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aftc-design: H-infinity Controller I and fault-observer synthesis for the half-car"};
  std::string config_path;
  std::string out_path;
  double rate_hz = 1000.0;
  bool json = false;
  app.add_option("--config", config_path, "vehicle/design YAML (default: built-in paper Table 1)")
      ->check(CLI::ExistingFile);
  app.add_option("--rate", rate_hz, "sample rate for the digital implementation [Hz]")
      ->check(CLI::PositiveNumber);
  app.add_option("--out", out_path, "write the gains file (YAML, or JSON if it ends in .json)");
  app.add_flag("--json", json, "print the report as JSON");
  UserOptions user;
  app.add_option("--controller-file", user.controller_file,
                 "a user's own Controller I (docs/own_gains.md); verified and reported beside the built-in design")
      ->check(CLI::ExistingFile);
  app.add_option("--observer-file", user.observer_file, "with --controller-file: a user's own observer gain L")
      ->check(CLI::ExistingFile);
  app.add_option("--export-controller", user.export_controller, "write Controller I as a controller file");
  app.add_option("--export-observer", user.export_observer, "write the observer gain as an observer file");
  bool compare = false;
  CompareOptions compare_options;
  app.add_flag("--compare", compare,
               "compare passive, the paper's Controller I and the ISO designs; --out is then a directory");
  app.add_option("--duration", compare_options.duration_s, "--compare: random-road simulation length [s] (>= 10)")
      ->check(CLI::Range(10.0, 3600.0));
  app.add_option("--seed", compare_options.seed, "--compare: random-road seed");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  try {
    aftc::VehicleConfig config;
    std::string source = "built-in defaults (paper Table 1)";
    if (!config_path.empty()) {
      config = aftc::load_vehicle_config(config_path);
      source = config_path;
    }
    if (compare) return compare_main(config, compare_options, out_path, json);
    if (!user.observer_file.empty() && user.controller_file.empty()) {
      std::fprintf(stderr, "aftc-design: error: --observer-file needs --controller-file\n");
      return 2;
    }
    if (!user.controller_file.empty()) return run_user_design(config, user, out_path, rate_hz, json);
    const auto t0 = std::chrono::steady_clock::now();  // design() is pure: timed here
    const aftc::DesignResult d = aftc::design(config);
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const aftc::SampledFigures s = aftc::sampled_figures(d, rate_hz);
    if (!out_path.empty()) aftc::write_gains_file(d, out_path, rate_hz);
    export_gains(d, user);
    if (json) {
      std::cout << report_json(d, s, elapsed_s).dump(2) << std::endl;
    } else {
      print_report(d, s, source, elapsed_s);
      if (!out_path.empty()) std::printf("Gains written to %s\n", out_path.c_str());
    }
    return 0;
  } catch (const aftc::ConfigError& e) {
    std::fprintf(stderr, "aftc-design: error: %s\n", e.what());
    return 2;
  } catch (const aftc::DesignError& e) {
    std::fprintf(stderr, "aftc-design: design failed: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aftc-design: error: %s\n", e.what());
    return 1;
  }
}
