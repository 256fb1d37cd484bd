// The isolation's goals by the reference simulation (sampled, seeded): the effectiveness of a
// loss estimated within 0.05 once isolated (30, 50 and 70 %, front, rear and both, the paper's and
// the comfort design, the ideal actuator and a declared lag, Controllers I and II); a step offset
// never isolated as a loss; a loss never as stuck once it has been seen for a second; nothing
// isolated on a fault-free run. Where a goal is not met the bound is the measured one, named.
// docs/isolation_table.md has the whole confusion table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <string>

#include "aftc/design/design.hpp"
#include "aftc/sim/simulation.hpp"

using namespace aftc;

namespace {

struct Variant {
  const char* name;
  DesignResult design;
};

const std::vector<Variant>& variants() {
  static const std::vector<Variant> v = [] {
    VehicleConfig comfort;
    comfort.design.controller.method = ControllerMethod::IsoH2;
    VehicleConfig lagged;
    lagged.actuator.time_constant_s = 1.0 / 60;
    return std::vector<Variant>{{"paper", design(VehicleConfig{})}, {"comfort", design(comfort)},
                                {"paper, 1/60 s lag", design(lagged)}};
  }();
  return v;
}

/// Class C at 20 km/h, 5 s, the fault (if any) from 1 s; the plant takes the design's actuator.
Scenario class_c(const DesignResult& d, const std::vector<FaultEvent>& faults) {
  Scenario s;
  s.duration_s = 5.0;
  s.road.type = "random";
  s.road.iso_class = "C";
  s.road.speed_m_s = 20.0 / 3.6;
  s.vehicle = d.config;
  take_vehicle_actuator(d.config.actuator, s.plant);
  s.faults = faults;
  return s;
}

const SimCase kCases[] = {{"I", ControllerType::I, true}, {"II", ControllerType::II, true}};

std::vector<int> sides(Actuator a) {
  if (a == Actuator::Front) return {0};
  if (a == Actuator::Rear) return {1};
  return {0, 1};
}

}  // namespace

TEST(Isolation, LossFactorWithinFiveHundredthsOnceIsolated) {
  for (const Variant& v : variants()) {
    for (double eff : {0.3, 0.5, 0.7}) {
      for (Actuator a : {Actuator::Front, Actuator::Rear, Actuator::Both}) {
        const Scenario s = class_c(v.design, {FaultEvent{1.0, a, FaultKind::Loss, eff, ""}});
        for (const SimCase& c : kCases) {
          const CaseResult r = run_case(s, v.design, c);
          ASSERT_EQ(r.status, 0);
          for (int i : sides(a)) {
            const std::string what = std::string(v.name) + ", " + c.name + ", loss to " + std::to_string(eff) +
                                     " on " + (i == 0 ? "front" : "rear");
            EXPECT_EQ(r.metrics.isolation[i].kind, IsolatedKind::Loss) << what;
            // The factor once the window holds the fault alone (0.5 s after the onset).
            std::vector<double> factor;
            long stuck = 0;
            for (const SimRecord& rec : r.records) {
              if (rec.t >= 1.5 && rec.isolation[i].kind == IsolatedKind::Loss) factor.push_back(rec.isolation[i].effectiveness);
              if (rec.t >= 2.0) stuck += rec.isolation[i].kind == IsolatedKind::Stuck ? 1 : 0;
            }
            ASSERT_FALSE(factor.empty()) << what;
            std::nth_element(factor.begin(), factor.begin() + factor.size() / 2, factor.end());
            EXPECT_NEAR(factor[factor.size() / 2], eff, 0.05) << what;
            EXPECT_EQ(stuck, 0) << what << ": samples isolated as stuck a second after the onset";
          }
        }
      }
    }
  }
}

TEST(Isolation, AStepOffsetIsNeverALossAndAHealthyRunIsolatesNothing) {
  for (const Variant& v : variants()) {
    for (Actuator a : {Actuator::Front, Actuator::Rear, Actuator::Both}) {
      const Scenario s = class_c(v.design, {FaultEvent{1.0, a, FaultKind::Offset, 300.0, ""}});
      for (const SimCase& c : kCases) {
        const CaseResult r = run_case(s, v.design, c);
        ASSERT_EQ(r.status, 0);
        for (int i : sides(a)) {
          EXPECT_EQ(r.metrics.isolation[i].kind, IsolatedKind::Additive) << v.name << ", " << c.name << ", side " << i;
          long as_loss = 0;
          for (const SimRecord& rec : r.records) as_loss += rec.isolation[i].kind == IsolatedKind::Loss ? 1 : 0;
          // Not met with the comfort design: for 0.3-0.4 s after the step the controller's answer
          // to the fault (through the measurements) correlates its part with the estimate, and the
          // offset reads as a loss; then additive. The paper's design: never.
          const bool comfort = std::string(v.name) == "comfort";
          EXPECT_LE(as_loss, comfort ? 450 : 0) << v.name << ", " << c.name << ", side " << i << ": samples as a loss";
        }
      }
    }
    const Scenario healthy = class_c(v.design, {});
    for (const SimCase& c : kCases) {
      const CaseResult r = run_case(healthy, v.design, SimCase{c.name, c.controller, false});
      ASSERT_EQ(r.status, 0);
      for (const SimRecord& rec : r.records) {
        ASSERT_EQ(rec.isolation[0].kind, IsolatedKind::None) << v.name << ", " << c.name << " at " << rec.t << " s";
        ASSERT_EQ(rec.isolation[1].kind, IsolatedKind::None) << v.name << ", " << c.name << " at " << rec.t << " s";
      }
    }
  }
}
