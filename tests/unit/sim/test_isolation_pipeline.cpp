// One isolation pipeline for every loop: a run's records, replayed through a fresh
// IsolationPipeline (the estimate, the command and its Controller I part of each sample, the
// diagnosis on |f_hat|), give back the recorded isolation, reconfiguration and command as seen,
// sample for sample and bit for bit, in both time modes and for Controllers I and II.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "aftc/runtime/controller_core.hpp"
#include "aftc/sim/simulation.hpp"
#include "../design_fixture.hpp"

using namespace aftc;

namespace {

Scenario faulty(FaultKind kind, Actuator where, double value, bool bump) {
  Scenario s;
  s.duration_s = 5.0;
  if (bump) {
    s.road.type = "bump";
    s.road.speed_m_s = 45.0 / 3.6;
    s.road.bump_start_s = 1.5;
  } else {
    s.road = test::class_c(20.0, false);
  }
  // On the bump, halfway over it: a stuck actuator then holds a force (stuck at 0 N it would be
  // a total loss).
  s.faults = {FaultEvent{bump ? 1.7 : 1.2, where, kind, value, ""}};
  return s;
}

/// Replays r through a fresh pipeline; returns the number of samples with a fault isolated.
long expect_replay_matches(const Scenario& s, const CaseResult& r, const std::string& what) {
  const DesignResult& d = test::paper_design();
  IsolationPipeline pipeline(d, s.isolation, s.record_rate_hz);
  CompensationSwitch compensation(s.diagnosis, s.record_rate_hz, r.sim_case.controller, r.sim_case.compensation);
  const bool reconfigures = s.isolation.enabled && r.sim_case.reconfigure && r.sim_case.controller == ControllerType::II;
  long isolated = 0;
  for (std::size_t k = 0; k < r.records.size(); ++k) {
    const SimRecord& rec = r.records[k];
    if (k > 0) pipeline.advance(r.records[k - 1].u, r.records[k - 1].uN);
    const double weight = compensation.update(std::max(std::abs(rec.f_hat[0]), std::abs(rec.f_hat[1])), true);
    const Eigen::Vector2d uC = -weight * (d.M * Eigen::Vector2d(rec.f_hat[0], rec.f_hat[1]));
    pipeline.isolate(rec.f_hat, true, rec.t, reconfigures, {uC(0), uC(1)});
    for (int i = 0; i < 2; ++i) {
      const IsolationState& got = pipeline.state(i);
      const IsolationState& want = rec.isolation[i];
      if (got.kind != want.kind || got.effectiveness != want.effectiveness || got.stuck_force_n != want.stuck_force_n ||
          pipeline.reconfiguration().weight(i) != rec.reconfigured[i] || pipeline.command_seen()[i] != rec.command_seen[i]) {
        ADD_FAILURE() << what << ": the replay differs at t = " << rec.t << " s on actuator " << i << ": kind "
                      << to_string(got.kind) << " vs " << to_string(want.kind) << ", reconfigured "
                      << pipeline.reconfiguration().weight(i) << " vs " << rec.reconfigured[i];
        return isolated;
      }
      isolated += got.kind != IsolatedKind::None ? 1 : 0;
    }
    EXPECT_EQ(compensation.requested(), rec.compensation_on) << what << " t = " << rec.t;
  }
  return isolated;
}

}  // namespace

TEST(IsolationPipeline, BothTimeModesRunTheOnePipeline) {
  struct Fault {
    const char* name;
    Scenario s;
  };
  const Fault faults[] = {{"stuck rear on the bump", faulty(FaultKind::Stuck, Actuator::Rear, 0, true)},
                          {"front at 50 % on class C", faulty(FaultKind::Loss, Actuator::Front, 0.5, false)}};
  for (const Fault& f : faults) {
    for (TimeMode mode : {TimeMode::Sampled, TimeMode::Continuous}) {
      for (const SimCase& c : {SimCase{"II_fault", ControllerType::II, true, CompensationMode::Auto, true},
                               SimCase{"II_paper", ControllerType::II, true, CompensationMode::Auto, false},
                               SimCase{"I_fault", ControllerType::I, true, CompensationMode::Auto, true}}) {
        Scenario s = f.s;
        s.time_mode = mode;
        const CaseResult r = run_case(s, test::paper_design(), c);
        ASSERT_EQ(r.status, 0);
        const std::string what = std::string(f.name) + ", " + to_string(mode) + ", " + c.name;
        // The fault is isolated in every run: the replay compares a pipeline at work.
        EXPECT_GT(expect_replay_matches(s, r, what), 1000) << what;
      }
    }
  }
}

TEST(IsolationPipeline, ControllerINeverReconfigures) {
  Scenario s = faulty(FaultKind::Stuck, Actuator::Rear, 0, true);
  for (TimeMode mode : {TimeMode::Sampled, TimeMode::Continuous}) {
    s.time_mode = mode;
    const CaseResult r = run_case(s, test::paper_design(), SimCase{"I_fault", ControllerType::I, true});
    ASSERT_EQ(r.status, 0);
    bool stuck_seen = false;
    for (const SimRecord& rec : r.records) {
      stuck_seen = stuck_seen || rec.isolation[1].kind == IsolatedKind::Stuck;
      ASSERT_EQ(rec.reconfigured[0], 0.0) << to_string(mode) << " t = " << rec.t;
      ASSERT_EQ(rec.reconfigured[1], 0.0) << to_string(mode) << " t = " << rec.t;
    }
    EXPECT_TRUE(stuck_seen) << to_string(mode);
  }
}
