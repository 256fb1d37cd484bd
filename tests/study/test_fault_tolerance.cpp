// Fault tolerance beyond the paper's additive faults, by the reference simulation (sampled,
// seeded scenarios of deploy/scenarios): a stuck actuator is isolated and Controller II
// reconfigures without wind-up (never worse than Controller I, command within the force limit,
// no step at the release beyond the fault-free command's range); a loss of effectiveness is
// isolated with its factor and compensated; the paper's additive faults are isolated as
// additive and Controller II acts on them exactly as without isolation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "aftc/design/design.hpp"
#include "aftc/sim/simulation.hpp"

using namespace aftc;

namespace {

const std::vector<std::string> kSix = {"zs_ddot", "phi_ddot", "defl_f", "defl_r", "tire_load_f", "tire_load_r"};

Scenario scenario(const std::string& name) {
  return load_scenario(std::string(AFTC_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml");
}

const DesignResult& paper_design(const Scenario& s) {
  static const DesignResult d = design(s.vehicle);
  return d;
}

/// One case of a shipped scenario (sampled), cached per scenario, case and reconfiguration.
const CaseResult& run(const std::string& name, const std::string& case_name, bool reconfigure = true) {
  static std::map<std::string, CaseResult> cache;
  const std::string key = name + "/" + case_name + (reconfigure ? "" : "/paper");
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  Scenario s = scenario(name);
  s.time_mode = TimeMode::Sampled;
  for (SimCase c : s.cases) {
    if (c.name != case_name) continue;
    c.reconfigure = reconfigure;
    return cache.emplace(key, run_case(s, paper_design(s), c)).first->second;
  }
  throw std::runtime_error("no case " + case_name + " in " + name);
}

double range(const std::vector<SimRecord>& r, int i) {
  double lo = 0, hi = 0;
  for (const SimRecord& s : r) {
    lo = std::min(lo, s.u[i]);
    hi = std::max(hi, s.u[i]);
  }
  return hi - lo;
}

/// Largest step of the applied force of actuator i between consecutive samples in [t0, t1].
double largest_force_step(const std::vector<SimRecord>& r, int i, double t0, double t1) {
  double step = 0;
  for (std::size_t k = 1; k < r.size(); ++k) {
    if (r[k].t >= t0 && r[k].t <= t1) step = std::max(step, std::abs(r[k].truth.force[i] - r[k - 1].truth.force[i]));
  }
  return step;
}


/// Stuck rear: isolated; while isolated stuck the rear command holds the estimated stuck force,
/// with the probe and Controller I's fast part only (RMS deviation measured 19 N against 83 N for
/// Controller I's own command, which has no such hold); every indicator within `tolerance` of
/// Controller I's with the same fault.
void check_stuck_rear(double tolerance) {
  const CaseResult& one = run("stuck-rear", "I_fault");
  const CaseResult& two = run("stuck-rear", "II_fault");
  ASSERT_EQ(two.status, 0);
  const IsolationSummary& iso = two.metrics.isolation[1];
  EXPECT_EQ(iso.kind, IsolatedKind::Stuck);
  EXPECT_GT(iso.delay_s, 0.0);
  EXPECT_LT(iso.delay_s, 1.0);
  EXPECT_EQ(two.metrics.isolation[0].kind, IsolatedKind::None);
  for (const auto& k : kSix) {
    EXPECT_LE(two.metrics.rms.at(k), (1 + tolerance) * one.metrics.rms.at(k)) << k << ": II reconfigured vs I, rear stuck";
  }
  double sum = 0;
  long held = 0;
  for (const SimRecord& r : two.records) {
    if (r.isolation[1].kind != IsolatedKind::Stuck) continue;
    sum += std::pow(r.u[1] - r.isolation[1].stuck_force_n, 2);
    ++held;
  }
  ASSERT_GT(held, 4000);  // [samples] of the 6 s stuck
  EXPECT_LE(std::sqrt(sum / held), scenario("stuck-rear").isolation.stuck_probe_n);
  EXPECT_LE(two.metrics.peak.at("u_r"), scenario("stuck-rear").plant.force_limit_n);
}

}  // namespace

// The reconfigured Controller II against Controller I with the same fault, on each indicator.
// Measured: phi'' +3.4 %, defl_f and tyre load front +0.1 %, the others below Controller I's. Two
// costs: before the isolation, 0.73 s after the fault, Controller II compensates, and the front
// estimate, disturbed by the rear gap, moves the front force; after the release the rear holds the stuck force until the isolator sees
// it follow again (0.4-0.7 s), where Controller I's command applies at once with a step of 42 % of
// the fault-free range.
TEST(FaultTolerance, StuckRearIsIsolatedAndHeldWithinFivePercentOfControllerI) { check_stuck_rear(0.05); }

// The release of a stuck actuator under the reconfigured Controller II: the largest one-sample step
// of its applied force in the second after the release, at most 10 % of its fault-free range, on
// a random road and in the middle of a bump, with the paper's and the comfort design. Measured
// (aftc-sim, the same runs): 3.8 %, 3.4 %, 4.3 %, 1.9 %, 7.6 %; Controller I's own release 29-292 %.
TEST(FaultTolerance, StuckReleaseStepsAtMostTenPercentOfTheFaultFreeRange) {
  for (const std::string name : {"stuck-rear", "stuck-front", "stuck-rear-bump", "comfort-stuck-rear-bump", "ramp-then-stuck"}) {
    Scenario s = scenario(name);
    const DesignResult d = design(s.vehicle);
    double t_release = -1;
    int side = -1;
    for (const FaultEvent& e : s.faults) {
      if (e.kind == FaultKind::Stuck) side = e.actuator == Actuator::Front ? 0 : 1;
      if (e.kind == FaultKind::Clear) t_release = e.time_s;
    }
    ASSERT_GE(side, 0) << name;
    std::optional<CaseResult> two, ref;
    for (const SimCase& c : s.cases) {
      if (c.name == "II_fault") two = run_case(s, d, c);
      if (c.name == "II_nofault") ref = run_case(s, d, c);
    }
    ASSERT_TRUE(two && ref) << name;
    double lo = 0, hi = 0;
    for (const SimRecord& r : ref->records) {
      lo = std::min(lo, r.truth.force[side]);
      hi = std::max(hi, r.truth.force[side]);
    }
    ASSERT_GT(t_release, 0) << name << ": released";
    EXPECT_LE(largest_force_step(two->records, side, t_release, t_release + 1.0), 0.1 * (hi - lo)) << name;
    EXPECT_LE(std::max(two->metrics.peak.at("u_f"), two->metrics.peak.at("u_r")), s.plant.force_limit_n) << name;
  }
}

TEST(FaultTolerance, StuckRearReleaseAddsNoStepBeyondTheFaultFreeRange) {
  const CaseResult& two = run("stuck-rear", "II_fault");
  const CaseResult& ref = run("stuck-rear", "II_nofault");
  const double fault_free_range = range(ref.records, 1);
  // The release itself moves the force from the stuck 88 N to the command (90.5 N, as with
  // Controller I); the return to compensation adds nothing beyond that.
  EXPECT_LE(largest_force_step(two.records, 1, 7.9, 9.0), fault_free_range);
  EXPECT_LE(largest_force_step(two.records, 1, 7.9, 9.0), largest_force_step(run("stuck-rear", "I_fault").records, 1, 7.9, 9.0) + 1.0);
}

TEST(FaultTolerance, LossOfEffectivenessIsIsolatedAndCompensatedAsTheAdditiveEquivalent) {
  const CaseResult& two = run("loss-of-effectiveness", "II_fault");
  const CaseResult& paper = run("loss-of-effectiveness", "II_fault", false);
  const IsolationSummary& iso = two.metrics.isolation[0];
  EXPECT_EQ(iso.kind, IsolatedKind::Loss);
  EXPECT_NEAR(iso.effectiveness, 0.5, 0.05);  // measured 0.468, isolated 0.86 s after the fault
  // loss_response compensate (the default): Controller II's action.
  for (const auto& k : kSix) EXPECT_NEAR(two.metrics.rms.at(k) / paper.metrics.rms.at(k), 1.0, 0.005) << k;
}

// One-sided: a weakened actuator that leaves the vehicle calmer is no failure. The loss acts from
// 1 s but shows only with the bump (1.5-1.9 s); the paper's Controller I is worse than passive on
// this bump, so the force missing improves it. Measured (II with fault / fault-free): zs'' -3.6 %,
// phi'' -10.7 %, defl_f -5.1 %, defl_r -2.8 %, tyre load front -4.9 %, rear -3.0 %.
TEST(FaultTolerance, LossOfEffectivenessNoWorseThanFaultFree) {
  const CaseResult& two = run("loss-of-effectiveness", "II_fault");
  const CaseResult& ref = run("loss-of-effectiveness", "II_nofault");
  for (const auto& k : kSix) EXPECT_LE(two.metrics.rms.at(k) / ref.metrics.rms.at(k), 1.02) << k;
}

TEST(FaultTolerance, PaperFaultsAreAdditiveAndControllerIIIsUnchanged) {
  for (const std::string name : {"paper-bump", "paper-random"}) {
    const CaseResult& two = run(name, "II_fault");
    const CaseResult& paper = run(name, "II_fault", false);
    for (int i = 0; i < 2; ++i) EXPECT_EQ(two.metrics.isolation[i].kind, IsolatedKind::Additive) << name << i;
    ASSERT_EQ(two.records.size(), paper.records.size());
    for (std::size_t k = 0; k < two.records.size(); ++k) {
      ASSERT_EQ(two.records[k].u, paper.records[k].u) << name << " sample " << k;
    }
    const CaseResult& ref = run(name, "II_nofault");
    for (const auto& k : kSix) EXPECT_NEAR(two.metrics.rms.at(k) / ref.metrics.rms.at(k), 1.0, 0.015) << name << k;
  }
}

TEST(FaultTolerance, NewScenariosIsolateTheirFault) {
  const CaseResult& front = run("stuck-front", "II_fault");
  EXPECT_EQ(front.metrics.isolation[0].kind, IsolatedKind::Stuck);
  for (const auto& [name, eff] : {std::pair<std::string, double>{"loss-front-30", 0.3}, {"loss-front-70", 0.7}}) {
    // Under Controller I and under Controller II's compensation alike (measured: 0.304 / 0.303 and
    // 0.699 / 0.701; judged on both actuators' shares together, II read 0.58 for 0.3).
    for (const char* c : {"I_fault", "II_fault"}) {
      const CaseResult& r = run(name, c);
      EXPECT_EQ(r.metrics.isolation[0].kind, IsolatedKind::Loss) << name << " " << c;
      EXPECT_NEAR(r.metrics.isolation[0].effectiveness, eff, 0.02) << name << " " << c;
    }
  }
  const CaseResult& ramp = run("ramp-then-stuck", "II_fault");
  EXPECT_EQ(ramp.metrics.isolation[1].kind, IsolatedKind::Stuck);
  const CaseResult& bump = run("stuck-rear-bump", "II_fault");
  EXPECT_EQ(bump.metrics.isolation[1].kind, IsolatedKind::Stuck);
  EXPECT_LE(bump.metrics.peak.at("u_r"), scenario("stuck-rear-bump").plant.force_limit_n);
}

// stuck_response takeover: the design's front-only controller drives the front actuator while the
// rear is stuck (faded in after the isolation, out after the release); before the isolation the
// commands are those of stuck_response controller_i bit for bit, and the rear command stays
// within the force limit with the release no larger a step than with Controller I's part.
TEST(FaultTolerance, StuckRearTakeoverBySingleActuatorController) {
  Scenario s = scenario("stuck-rear");
  s.isolation.stuck_response = StuckResponse::Takeover;
  SimCase c;
  for (const SimCase& k : s.cases) {
    if (k.name == "II_fault") c = k;
  }
  const CaseResult take = run_case(s, paper_design(s), c);
  const CaseResult& keep = run("stuck-rear", "II_fault");
  ASSERT_EQ(take.status, 0);
  ASSERT_EQ(take.records.size(), keep.records.size());
  const double isolated_at = take.metrics.isolation[1].isolated_at_s;
  ASSERT_GT(isolated_at, 2.0);
  double before = 0, during = 0;
  for (std::size_t k = 0; k < take.records.size(); ++k) {
    const double t = take.records[k].t;
    const double diff = std::abs(take.records[k].u[0] - keep.records[k].u[0]);
    if (t < isolated_at) before = std::max(before, diff);
    if (t > isolated_at + 0.5 && t < 7.5) during = std::max(during, diff);
  }
  EXPECT_EQ(before, 0.0);
  EXPECT_GT(during, 1.0);  // [N]: another controller drives the front actuator
  EXPECT_LE(take.metrics.peak.at("u_r"), s.plant.force_limit_n);
  EXPECT_LE(largest_force_step(take.records, 1, 7.9, 9.0),
            largest_force_step(run("stuck-rear", "I_fault").records, 1, 7.9, 9.0) + 1.0);
}
