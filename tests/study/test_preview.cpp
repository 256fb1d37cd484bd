// The wheelbase preview's goals by the reference simulation (sampled, seeded, 60 s random roads,
// rear delayed): the comfort design with preview against passive and against the same comfort
// controller without preview, with a wrong believed speed, on the paper's bump, with the paper's
// fault under Controller II, and with a stuck actuator. The figures measured are in
// docs/results.md ("Wheelbase preview").
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "aftc/design/design.hpp"
#include "aftc/sim/simulation.hpp"
#include "../unit/design_fixture.hpp"

using namespace aftc;

namespace {

using test::preview_design;

Scenario random_road(const std::string& iso_class, double kmh, double speed_error = 0) {
  Scenario s;
  s.vehicle = preview_design().config;
  take_vehicle_actuator(s.vehicle.actuator, s.plant);
  s.duration_s = 60;
  s.seed = s.road.seed = 7;
  s.road.type = "random";
  s.road.iso_class = iso_class;
  s.road.speed_m_s = kmh / 3.6;
  s.road.rear_delayed = true;
  s.preview_speed_error = speed_error;
  return s;
}

const SimCase kPassive{"passive", ControllerType::Passive, false};
const SimCase kComfort{"comfort", ControllerType::I, false, CompensationMode::Auto, true, false};
const SimCase kPreview{"preview", ControllerType::I, false};

struct Figures {
  double wk = 0;
  std::array<double, 2> defl{}, tyre{};
};
Figures figures(const Scenario& s, const SimCase& c) {
  const CaseResult r = run_case(s, preview_design(), c);
  EXPECT_EQ(r.status, 0);
  return {r.metrics.comfort.wk_rms, {r.metrics.rms.at("defl_f"), r.metrics.rms.at("defl_r")},
          {r.metrics.rms.at("tire_load_f"), r.metrics.rms.at("tire_load_r")}};
}

struct Road {
  const char* iso_class;
  double kmh;
};
constexpr Road kRoads[] = {{"C", 20}, {"C", 72}, {"D", 40}};

}  // namespace

// Goals: Wk zs'' >= 20 % below passive and >= 8 % below the comfort controller without preview,
// deflections <= passive, tyre loads <= passive + 10 %. Measured (2026-12-24): Wk vs passive
// -22.0 / -43.0 / -32.0 %, vs comfort -11.6 / -30.9 / -21.1 % (C 20, C 72, D 40 km/h).
TEST(Preview, MeetsItsComfortGoalsOnTheThreeRoads) {
  for (const Road& road : kRoads) {
    const Scenario s = random_road(road.iso_class, road.kmh);
    const Figures passive = figures(s, kPassive), comfort = figures(s, kComfort), preview = figures(s, kPreview);
    const std::string at = std::string(road.iso_class) + " at " + std::to_string(road.kmh) + " km/h";
    EXPECT_LE(preview.wk, 0.80 * passive.wk) << at;
    EXPECT_LE(preview.wk, 0.92 * comfort.wk) << at;
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE(preview.defl[i], passive.defl[i]) << at << ", deflection " << i;
      EXPECT_LE(preview.tyre[i], 1.10 * passive.tyre[i]) << at << ", tyre load " << i;
    }
  }
}

// A believed speed 10 % off: the delay measured from the road corrects it (and until then the
// previewed road is averaged over the delay's uncertainty). Measured: the same Wk as with the
// right speed to 0.1 %, every case below the comfort controller's.
TEST(Preview, AWrongBelievedSpeedIsNoWorseThanNoPreview) {
  for (const Road& road : kRoads) {
    const Figures comfort = figures(random_road(road.iso_class, road.kmh), kComfort);
    for (double error : {-0.1, 0.1}) {
      const Scenario s = random_road(road.iso_class, road.kmh, error);
      const CaseResult r = run_case(s, preview_design(), kPreview);
      const std::string at = std::string(road.iso_class) + " at " + std::to_string(road.kmh) + " km/h, speed error " +
                             std::to_string(error);
      EXPECT_LT(r.metrics.comfort.wk_rms, comfort.wk) << at;
      // The delay is measured: the speed it shows is the vehicle's within 1 %.
      EXPECT_NEAR(r.records.back().speed_measured, s.road.speed_m_s, 0.01 * s.road.speed_m_s) << at;
    }
  }
}

// The paper's bump (100 mm x 5 m, 45 km/h). Rear delayed: Wk zs'' no worse than without preview
// (measured -2.3 %). Rear at the same time as the front (the paper's idealised road, no
// wheelbase track): the preview sees it and withholds itself within the bump's first samples, so
// the run equals the comfort controller's (measured: to 1e-4).
TEST(Preview, OnThePaperBumpNoWorseThanWithout) {
  for (bool delayed : {true, false}) {
    Scenario s = random_road("C", 45);
    s.duration_s = 6;
    s.road.type = "bump";
    s.road.bump_height_m = 0.1;
    s.road.bump_length_m = 5.0;
    s.road.bump_start_s = 1.0;
    s.road.rear_delayed = delayed;
    const double comfort = figures(s, kComfort).wk;
    const CaseResult r = run_case(s, preview_design(), kPreview);
    EXPECT_LE(r.metrics.comfort.wk_rms, comfort * (delayed ? 1.0 : 1.001)) << (delayed ? "delayed" : "same time");
    if (!delayed) {
      EXPECT_EQ(r.records.back().preview_state, PreviewState::NotDelayed);
    }
  }
}

// The paper's ramp fault on both actuators under Controller II with the preview: compensated to
// within 2 % of the fault-free run (Wk zs'', zs'' RMS). Measured: within 0.1 %.
TEST(Preview, CoexistsWithTheObserverAndTheCompensation) {
  Scenario s = random_road("C", 72);
  s.duration_s = 20;
  s.faults = {FaultEvent{5.0, Actuator::Both, FaultKind::Ramp, 100.0, ""},
              FaultEvent{7.0, Actuator::Both, FaultKind::Ramp, -100.0, ""},
              FaultEvent{9.0, Actuator::Both, FaultKind::Offset, 0.0, ""}};
  const CaseResult free = run_case(s, preview_design(), SimCase{"II_nofault", ControllerType::II, false});
  const CaseResult faulty = run_case(s, preview_design(), SimCase{"II_fault", ControllerType::II, true});
  EXPECT_GT(faulty.metrics.compensation_on_fraction, 0.1);
  EXPECT_NEAR(faulty.metrics.comfort.wk_rms, free.metrics.comfort.wk_rms, 0.02 * free.metrics.comfort.wk_rms);
  EXPECT_NEAR(faulty.metrics.rms.at("zs_ddot"), free.metrics.rms.at("zs_ddot"), 0.02 * free.metrics.rms.at("zs_ddot"));
  long active = 0;
  for (const SimRecord& r : faulty.records) active += r.preview_state == PreviewState::Active ? 1 : 0;
  EXPECT_GT(active, 0.9 * faulty.records.size());  // the fault does not withhold the preview
}

// The front actuator stuck from 5 s (Controller II, isolation): once it is isolated as stuck the
// preview is withheld (state stuck, weight 0 within fade_out_s) to the end.
TEST(Preview, IsWithheldWhileAnActuatorIsStuck) {
  Scenario s = random_road("C", 72);
  s.duration_s = 15;
  s.isolation.enabled = true;
  s.faults = {FaultEvent{5.0, Actuator::Front, FaultKind::Stuck, 0.0, ""}};
  const CaseResult r = run_case(s, preview_design(), SimCase{"II_fault", ControllerType::II, true});
  ASSERT_GT(r.metrics.isolation[0].isolated_at_s, 5.0);
  const double withheld_by = r.metrics.isolation[0].isolated_at_s + s.preview.fade_out_s + 1e-3;
  long checked = 0;
  for (const SimRecord& x : r.records) {
    if (x.t > 0.5 && x.t < 4.9) {  // after the line filled
      EXPECT_EQ(x.preview_state, PreviewState::Active) << x.t;
    }
    if (x.t < withheld_by || x.isolation[0].kind != IsolatedKind::Stuck) continue;
    EXPECT_EQ(x.preview_state, PreviewState::Stuck) << x.t;
    EXPECT_EQ(x.preview_weight, 0.0) << x.t;
    ++checked;
  }
  EXPECT_GT(checked, 5000);
}
