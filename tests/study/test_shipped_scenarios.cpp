// Every scenario shipped in deploy/scenarios/ runs to its end in both time modes (sampled and
// continuous), every case, with the design its vehicle file asks for: no case ends with a
// failure status; where the plant is linear the exact integrator agrees with CVODE. (The scenarios
// are found by listing the directory: a new one is covered.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "aftc/config/config_error.hpp"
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
    if (mode == TimeMode::Continuous && d.preview.given()) {
      // The wheelbase preview runs in the sampled loop only: a continuous run of it is refused,
      // and runs without it.
      const auto previewed = std::find_if(s.cases.begin(), s.cases.end(), [](const SimCase& c) {
        return c.preview && c.controller != ControllerType::Passive;
      });
      if (previewed != s.cases.end()) {
        EXPECT_THROW(run_case(s, d, *previewed), InvalidSetting) << s.name;
      }
      s.preview.enabled = false;
    }
    for (const SimCase& c : s.cases) {
      const CaseResult r = run_case(s, d, c);
      EXPECT_EQ(r.status, 0) << s.name << ", " << to_string(mode) << ", " << c.name << ": ended at t = "
                             << (r.records.empty() ? 0.0 : r.records.back().t) << " s";
      EXPECT_EQ(static_cast<long>(r.records.size()), std::lround(s.duration_s * s.record_rate_hz))
          << s.name << ", " << to_string(mode) << ", " << c.name;
    }
  }
}

/// |a - b| within rel of the larger magnitude, or of `floor` if both are smaller.
::testing::AssertionResult within_relative(const std::string& what, double a, double b, double rel, double floor = 1e-12) {
  if (std::abs(a - b) <= rel * std::max({std::abs(a), std::abs(b), floor})) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": cvode " << a << ", exact " << b << " (relative "
                                       << std::abs(a - b) / std::max(std::abs(a), std::abs(b)) << ")";
}

// plant.integrator exact against the reference, CVODE converged (rtol 1e-10, atol 1e-12; at its
// default rtol 1e-6 CVODE's own error in these RMS is up to ~3e-5), on every shipped scenario with
// a linear plant, sampled: every RMS of every case within 1e-5 relative.
TEST_P(ShippedScenario, ExactIntegratorAgreesWithCvodeOnEveryRms) {
  Scenario s = load_scenario(GetParam());
  if (s.plant.saturation || s.plant.tyre_liftoff) GTEST_SKIP() << s.name << ": the plant is not linear";
  s.time_mode = TimeMode::Sampled;
  const DesignResult& d = design_for(s);
  for (const SimCase& c : s.cases) {
    s.plant.integrator = PlantIntegrator::Cvode;
    s.plant.tolerances.relative = 1e-10;
    s.plant.tolerances.absolute = 1e-12;
    const CaseResult ref = run_case(s, d, c);
    s.plant.integrator = PlantIntegrator::Exact;
    const CaseResult ex = run_case(s, d, c);
    ASSERT_EQ(ref.status, 0);
    ASSERT_EQ(ex.status, 0);
    const std::string at = s.name + ", " + c.name + ", ";
    for (const auto& [name, value] : ref.metrics.rms) EXPECT_TRUE(within_relative(at + "rms " + name, value, ex.metrics.rms.at(name), 1e-5));
    EXPECT_TRUE(within_relative(at + "Wk rms", ref.metrics.comfort.wk_rms, ex.metrics.comfort.wk_rms, 1e-5));
    EXPECT_TRUE(within_relative(at + "fault rms", ref.metrics.fault_front.rms_true, ex.metrics.fault_front.rms_true, 1e-5));
    // Where no fault acts (or a loss without command) the estimate is the high-gain observer's
    // noise, ~1e-4 fault units, which amplifies rounding-level differences of y: relative to at
    // least 0.01 fault units there.
    EXPECT_TRUE(within_relative(at + "f_hat rms", ref.metrics.fault_front.rms_estimate, ex.metrics.fault_front.rms_estimate, 1e-5, 0.01));
  }
}

INSTANTIATE_TEST_SUITE_P(DeployScenarios, ShippedScenario, ::testing::ValuesIn(shipped_scenarios()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = std::filesystem::path(info.param).stem().string();
                           for (char& ch : n) if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

}  // namespace
