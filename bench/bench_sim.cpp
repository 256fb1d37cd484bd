// Speed of the single-process reference run, as aftc-sim runs it with one worker thread: every
// case of a scenario (default: the paper bump study, 6 cases x 10 s at 1 kHz, sampled), gains read
// from a gains file, each case's CSV written. Wall and CPU time.
//
//   aftc-bench-sim [scenario.yaml] [--integrator cvode|exact] [--gains FILE] [--repeat N]
//
// Without --gains the design is synthesized once and written to a temporary gains file, which
// is then read back as aftc-sim --gains reads it. --repeat: the best of N runs (default 3).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "aftc/design/design.hpp"
#include "aftc/design/gains_file.hpp"
#include "aftc/sim/run_report.hpp"
#include "aftc/sim/simulation.hpp"

#ifndef AFTC_SOURCE_DIR
#define AFTC_SOURCE_DIR "."
#endif

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int usage() {
  std::fprintf(stderr, "usage: aftc-bench-sim [scenario.yaml] [--integrator cvode|exact] [--gains FILE] [--repeat N]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = std::string(AFTC_SOURCE_DIR) + "/deploy/scenarios/paper-bump.yaml", integrator, gains;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--integrator" || a == "--gains" || a == "--repeat") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--integrator") integrator = v;
      if (a == "--gains") gains = v;
      if (a == "--repeat") repeat = std::max(1, std::atoi(v.c_str()));
    } else if (!a.empty() && a[0] != '-') {
      path = a;
    } else {
      return usage();
    }
  }
  if (!integrator.empty() && integrator != "cvode" && integrator != "exact") return usage();
  try {
    aftc::Scenario s = aftc::load_scenario(path);
    if (!integrator.empty()) {
      s.plant.integrator = integrator == "exact" ? aftc::PlantIntegrator::Exact : aftc::PlantIntegrator::Cvode;
      aftc::validate_plant_config(s.plant);
      aftc::check_plant_integrator(s);
    }
    const std::string dir = std::filesystem::temp_directory_path() / ("aftc-bench-sim-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    if (gains.empty()) {
      gains = dir + "/gains.yaml";
      aftc::write_gains_file(aftc::design(s.vehicle), gains);
    }
    const aftc::DesignResult d = aftc::load_gains_for(gains, s.vehicle);
    double best_wall = 1e300, best_cpu = 0, best_csv = 0;
    long steps = 0;
    for (int r = 0; r < repeat; ++r) {
      steps = 0;
      double csv_s = 0;
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpu_seconds();
      for (const auto& c : s.cases) {
        const auto result = aftc::run_case(s, d, c);
        const double w0 = cpu_seconds();
        aftc::write_case_csv(dir + "/" + c.name + ".csv", result.records);
        csv_s += cpu_seconds() - w0;
        steps += std::lround(s.duration_s * s.rate_hz);
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (wall < best_wall) {
        best_wall = wall;
        best_cpu = cpu_seconds() - c0;
        best_csv = csv_s;
      }
    }
    std::filesystem::remove_all(dir);
    std::printf("%s, integrator %s, CSV on: %zu cases, %ld loop steps in %.3f s wall (%.3f s CPU, of which "
                "CSV writing %.3f s), one thread: %.0f steps/s, %.2f us/step (%.0fx real time)\n",
                s.name.c_str(), aftc::to_string(s.plant.integrator), s.cases.size(), steps, best_wall, best_cpu, best_csv,
                steps / best_wall, 1e6 * best_wall / steps, steps / best_wall / s.rate_hz);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aftc-bench-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
