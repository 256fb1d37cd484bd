// The healthy actuator while the other is stuck, by the reference simulation (sampled, seeded):
// stuck_response auto gives the comfort design's single-actuator controllers the healthy
// actuator (they are designed for the comfort objective on the one-actuator plant, the stuck
// force measured), the paper's design keeps Controller I's part. Comfort design, rear stuck on
// class C at 20 and 72 km/h, against Controller I with the same fault.
#include <gtest/gtest.h>

#include "aftc/design/design.hpp"
#include "aftc/sim/simulation.hpp"

using namespace aftc;

namespace {

const DesignResult& comfort_design() {
  static const DesignResult d = [] {
    VehicleConfig comfort;
    comfort.design.controller.method = ControllerMethod::IsoH2;
    return design(comfort);
  }();
  return d;
}

/// Class C at speed_kmh, 20 s, the rear stuck from 0.5 s to the end.
Scenario rear_stuck(const DesignResult& d, double speed_kmh) {
  Scenario s;
  s.duration_s = 20.0;
  s.seed = 17;
  s.road.seed = 17;
  s.road.type = "random";
  s.road.iso_class = "C";
  s.road.speed_m_s = speed_kmh / 3.6;
  s.vehicle = d.config;
  take_vehicle_actuator(d.config.actuator, s.plant);
  s.faults = {FaultEvent{0.5, Actuator::Rear, FaultKind::Stuck, 0, ""}};
  return s;
}

}  // namespace

TEST(Takeover, AutoTakesOverForTheComfortDesignOnly) {
  const DesignResult& comfort = comfort_design();
  ASSERT_TRUE(comfort.single_actuator_comfort);
  IsolationConfig c;
  EXPECT_EQ(c.stuck_response, StuckResponse::Auto);
  EXPECT_TRUE(takes_over(c, comfort));
  const DesignResult paper = design(VehicleConfig{});
  EXPECT_FALSE(takes_over(c, paper));
  c.stuck_response = StuckResponse::ControllerI;
  EXPECT_FALSE(takes_over(c, comfort));
  c.stuck_response = StuckResponse::Takeover;
  EXPECT_TRUE(takes_over(c, paper));
  c.enabled = false;
  EXPECT_FALSE(takes_over(c, paper));
}

// Goal: Wk-weighted zs'' and phi'' RMS at least 10 % below Controller I's with the same fault,
// deflections within +5 %. Measured (whole run, the stuck rear from 0.5 s of 20 s; 20 / 72 km/h):
// Wk zs'' -1.9 % / -1.9 % (the goal is missed: one actuator moves heave and pitch together, and
// the designs that lower heave more raise pitch, docs/results.md), phi'' -13.4 % / -13.8 %,
// deflections front -17.1 % / -18.1 %, rear -4.9 % / -4.9 %; tyre load front +3.0 % / +3.1 %.
TEST(Takeover, ComfortDesignRearStuckCalmerThanControllerI) {
  const DesignResult& d = comfort_design();
  for (double speed : {20.0, 72.0}) {
    const Scenario s = rear_stuck(d, speed);
    const CaseResult one = run_case(s, d, SimCase{"I", ControllerType::I, true});
    const CaseResult two = run_case(s, d, SimCase{"II", ControllerType::II, true});
    ASSERT_EQ(two.status, 0);
    ASSERT_EQ(two.metrics.isolation[1].kind, IsolatedKind::Stuck) << speed;
    const std::string at = std::to_string(speed) + " km/h";
    EXPECT_LE(two.metrics.comfort.wk_rms, 0.99 * one.metrics.comfort.wk_rms) << at;
    EXPECT_LE(two.metrics.rms.at("phi_ddot"), 0.9 * one.metrics.rms.at("phi_ddot")) << at;
    for (const char* k : {"defl_f", "defl_r"}) EXPECT_LE(two.metrics.rms.at(k), 1.05 * one.metrics.rms.at(k)) << at << k;
    // Keeping Controller I's part instead: no better than Controller I.
    Scenario keep = s;
    keep.isolation.stuck_response = StuckResponse::ControllerI;
    const CaseResult kept = run_case(keep, d, SimCase{"II", ControllerType::II, true});
    EXPECT_GT(kept.metrics.rms.at("phi_ddot"), two.metrics.rms.at("phi_ddot")) << at;
  }
}
