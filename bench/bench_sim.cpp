// Speed of the single-process reference run: the paper bump study (6 cases x 10 s at 1 kHz,
// sampled), single-threaded, and the plant core alone. Usage: aftc-bench-sim [scenario.yaml]
#include <chrono>
#include <cstdio>
#include <string>

#include "aftc/design/design.hpp"
#include "aftc/sim/simulation.hpp"

#ifndef AFTC_SOURCE_DIR
#define AFTC_SOURCE_DIR "."
#endif

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(AFTC_SOURCE_DIR) + "/deploy/scenarios/paper-bump.yaml";
  const aftc::Scenario s = aftc::load_scenario(path);
  const aftc::DesignResult d = aftc::design(s.vehicle);
  long steps = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& c : s.cases) {
    const auto r = aftc::run_case(s, d, c);
    steps += static_cast<long>(r.records.size());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %zu cases, %ld loop steps in %.3f s single-threaded: %.0f steps/s (%.1fx real time)\n",
              s.name.c_str(), s.cases.size(), steps, wall, steps / wall, steps / wall / s.rate_hz);
  return 0;
}
