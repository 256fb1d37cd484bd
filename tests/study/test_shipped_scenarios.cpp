// Every scenario shipped in deploy/scenarios/ runs to its end in both time modes (sampled and
// continuous), every case, with the design its vehicle file asks for: no case ends with a
// failure status. (The scenarios are found by listing the directory: a new one is covered.)
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "aftc/design/design.hpp"
#include "aftc/sim/simulation.hpp"

using namespace aftc;

namespace {

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> paths;
  for (const auto& e : std::filesystem::directory_iterator(std::string(AFTC_SOURCE_DIR) + "/deploy/scenarios")) {
    if (e.path().extension() == ".yaml") paths.push_back(e.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

/// One design per vehicle file (several scenarios share one).
const DesignResult& design_for(const Scenario& s) {
  static std::map<std::string, DesignResult> designs;
  auto it = designs.find(s.vehicle_path);
  if (it == designs.end()) it = designs.emplace(s.vehicle_path, design(s.vehicle)).first;
  return it->second;
}

class ShippedScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScenario, EveryCaseRunsToTheEndInBothTimeModes) {
  Scenario s = load_scenario(GetParam());
  const DesignResult& d = design_for(s);
  for (TimeMode mode : {TimeMode::Sampled, TimeMode::Continuous}) {
    s.time_mode = mode;
    for (const SimCase& c : s.cases) {
      const CaseResult r = run_case(s, d, c);
      EXPECT_EQ(r.status, 0) << s.name << ", " << to_string(mode) << ", " << c.name << ": ended at t = "
                             << (r.records.empty() ? 0.0 : r.records.back().t) << " s";
      EXPECT_EQ(static_cast<long>(r.records.size()), std::lround(s.duration_s * s.record_rate_hz))
          << s.name << ", " << to_string(mode) << ", " << c.name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(DeployScenarios, ShippedScenario, ::testing::ValuesIn(shipped_scenarios()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = std::filesystem::path(info.param).stem().string();
                           for (char& ch : n) if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

}  // namespace
