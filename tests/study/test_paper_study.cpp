// The paper's two studies run by the reference simulation, checked against the claims that
// hold up (docs/MODEL.md, docs/results.md): Controller II under fault within 1% of fault-free (also
// with the comfort controller of vehicle-comfort.yaml as Controller I),
// Controller I degrades suspension deflection, fault RMS estimated within 2%, sampled and
// continuous time agree within 1%, and runs are reproducible bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "aftc/design/design.hpp"
#include "aftc/sim/simulation.hpp"

using namespace aftc;

namespace {

struct Study {
  Scenario scenario;
  std::map<std::string, CaseResult> cases;
};

const DesignResult& design_for(const Scenario& s) {
  static const DesignResult d = design(s.vehicle);
  return d;
}

/// The comfort controller (beyond the paper): Controller I from deploy/config/vehicle-comfort.yaml
/// (iso_h2), the paper's observer and compensation on top.
const DesignResult& comfort_design() {
  static const DesignResult d =
      design(load_vehicle_config(std::string(AFTC_SOURCE_DIR) + "/deploy/config/vehicle-comfort.yaml"));
  return d;
}

Study run(const std::string& name, TimeMode mode, const DesignResult* with = nullptr) {
  Study st;
  st.scenario = load_scenario(std::string(AFTC_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml");
  st.scenario.time_mode = mode;
  const DesignResult& d = with ? *with : design_for(st.scenario);
  for (const SimCase& c : st.scenario.cases) st.cases[c.name] = run_case(st.scenario, d, c);
  return st;
}

const Study& sampled(const std::string& name) {
  static std::map<std::string, Study> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, run(name, TimeMode::Sampled)).first;
  return it->second;
}

const std::vector<std::string> kSix = {"zs_ddot", "phi_ddot", "defl_f", "defl_r", "tire_load_f", "tire_load_r"};

/// tolerance: Controller II with fault against fault-free (bump 1%; random 1.5%: on seed 1 the
/// observer's ramp lag, the same +-0.2 units the paper reports, correlates with a slow deflection
/// wander and gives +1.2% on deflection; 11 of seeds 2-12 stay within 1%, see README).
/// min_defl_increase: Controller I with fault against fault-free (bump: the paper's Table 2 shows
/// +41%/+45%; random: no table in the paper, we measure +5% to +26% over seeds, +18% on seed 1).
/// The fault-tolerance claims, for whichever Controller I the study ran with: Controller II under
/// the fault within `tolerance` of its own fault-free response, the fault estimated within 2%,
/// detected within 0.5 s, and no compensation without a fault.
void check_fault_tolerance(const Study& st, const std::string& name, double tolerance) {
  for (const auto& [n, c] : st.cases) ASSERT_EQ(c.status, 0) << n;
  const CaseMetrics& ref = st.cases.at("II_nofault").metrics;
  const CaseMetrics& two = st.cases.at("II_fault").metrics;
  for (const auto& k : kSix) {
    EXPECT_NEAR(two.rms.at(k) / ref.rms.at(k), 1.0, tolerance) << name << " Controller II with fault, " << k;
    // Without a fault the diagnosis stays silent: Controller II is Controller I exactly.
    EXPECT_EQ(ref.rms.at(k), st.cases.at("I_nofault").metrics.rms.at(k)) << k;
  }
  for (const FaultEstimationMetrics* f : {&two.fault_front, &two.fault_rear}) {
    EXPECT_GT(f->rms_true, 0.5);
    EXPECT_NEAR(f->rms_estimate / f->rms_true, 1.0, 0.02) << name;
  }
  EXPECT_GT(two.detection_delay_s, 0.0);
  EXPECT_LT(two.detection_delay_s, 0.5);
  EXPECT_DOUBLE_EQ(st.cases.at("II_nofault").metrics.compensation_on_fraction, 0.0);
}

void check_paper_claims(const std::string& name, double tolerance, double min_defl_increase) {
  const Study& st = sampled(name);
  check_fault_tolerance(st, name, tolerance);
  const CaseMetrics& ref = st.cases.at("II_nofault").metrics;
  const CaseMetrics& one = st.cases.at("I_fault").metrics;
  EXPECT_GE(one.rms.at("defl_f"), (1 + min_defl_increase) * ref.rms.at("defl_f")) << name;
  EXPECT_GE(one.rms.at("defl_r"), (1 + min_defl_increase) * ref.rms.at("defl_r")) << name;
}

void check_sampled_vs_continuous(const std::string& name) {
  const Study& s = sampled(name);
  const Study c = run(name, TimeMode::Continuous);
  for (const auto& [case_name, result] : s.cases) {
    const CaseMetrics& a = result.metrics;
    const CaseMetrics& b = c.cases.at(case_name).metrics;
    for (const auto& k : kIndicatorNames) {
      if (a.rms.at(k) == 0.0) {
        EXPECT_EQ(b.rms.at(k), 0.0);
        continue;
      }
      EXPECT_NEAR(b.rms.at(k) / a.rms.at(k), 1.0, 0.01) << name << " " << case_name << " " << k;
    }
  }
}

}  // namespace

TEST(PaperStudy, BumpClaims) { check_paper_claims("paper-bump", 0.01, 0.30); }
TEST(PaperStudy, RandomClaims) { check_paper_claims("paper-random", 0.015, 0.10); }

// The fault-tolerant layer (observer + compensation, unchanged) on top of the comfort controller.
TEST(ComfortStudy, BumpControllerIIWithinOnePercentOfFaultFree) {
  check_fault_tolerance(run("paper-bump", TimeMode::Sampled, &comfort_design()), "paper-bump (iso_h2)", 0.01);
}
TEST(ComfortStudy, RandomControllerIIWithinOnePercentOfFaultFree) {
  check_fault_tolerance(run("paper-random", TimeMode::Sampled, &comfort_design()), "paper-random (iso_h2)", 0.01);
}
TEST(ComfortStudy, ComfortControllerBeatsThePapersOnTheBump) {
  const Study paper = run("paper-bump", TimeMode::Sampled);
  const Study comfort = run("paper-bump", TimeMode::Sampled, &comfort_design());
  const CaseMetrics& p = paper.cases.at("II_nofault").metrics;
  const CaseMetrics& c = comfort.cases.at("II_nofault").metrics;
  EXPECT_LT(c.comfort.wk_rms, 0.8 * p.comfort.wk_rms);
  EXPECT_LT(c.rms.at("defl_f"), p.rms.at("defl_f"));
  EXPECT_LT(c.rms.at("defl_r"), p.rms.at("defl_r"));
}

TEST(PaperStudy, BumpFaultIsThePapersTriangle) {
  // MODEL.md: 0 -> 13.5 -> 0 units ending at 5.7 s, RMS over 10 s 5.7276.
  const CaseMetrics& m = sampled("paper-bump").cases.at("II_fault").metrics;
  EXPECT_NEAR(m.fault_front.rms_true, 5.7276, 1e-3);
  EXPECT_NEAR(m.fault_rear.rms_true, 5.7276, 1e-3);
}

TEST(PaperStudy, BumpSampledAgreesWithContinuous) { check_sampled_vs_continuous("paper-bump"); }
TEST(PaperStudy, RandomSampledAgreesWithContinuous) { check_sampled_vs_continuous("paper-random"); }

TEST(PaperStudy, RunsAreReproducibleBitForBit) {
  const Study& a = sampled("paper-random");
  const CaseResult b = run_case(a.scenario, design_for(a.scenario), a.scenario.cases.back());
  const CaseResult& ref = a.cases.at(b.sim_case.name);
  ASSERT_EQ(ref.records.size(), b.records.size());
  for (std::size_t i = 0; i < b.records.size(); i += 97) {
    EXPECT_EQ(ref.records[i].truth.x, b.records[i].truth.x);
    EXPECT_EQ(ref.records[i].u, b.records[i].u);
    EXPECT_EQ(ref.records[i].f_hat, b.records[i].f_hat);
  }
  EXPECT_EQ(ref.metrics.rms, b.metrics.rms);
}

// Controller I and the half-car are linear: on the random road the response to road + fault is
// the response to the road plus the response to the fault alone (flat road), sample by sample.
// This is why the random study's Controller I deflection increase is fixed by the fault-to-road
// deflection ratio (docs/random_road_analysis.py, README), not by anything the loop does.
TEST(PaperStudy, RandomRoadControllerIResponseIsRoadPlusFault) {
  const Study& st = sampled("paper-random");
  Scenario flat = st.scenario;
  flat.road = RoadConfig{};  // flat
  ASSERT_EQ(flat.road.type, "flat");
  const SimCase fault_case{"I_fault", ControllerType::I, true, CompensationMode::Auto};
  const CaseResult fault_only = run_case(flat, design_for(flat), fault_case);
  const std::vector<SimRecord>& both = st.cases.at("I_fault").records;
  const std::vector<SimRecord>& road_only = st.cases.at("I_nofault").records;
  ASSERT_EQ(both.size(), fault_only.records.size());
  ASSERT_EQ(both.size(), road_only.size());
  auto worst = [&](auto field) {
    double err = 0, peak = 0;
    for (std::size_t i = 0; i < both.size(); ++i) {
      err = std::max(err, std::abs(field(both[i]) - field(road_only[i]) - field(fault_only.records[i])));
      peak = std::max(peak, std::abs(field(both[i])));
    }
    return err / peak;
  };
  EXPECT_LT(worst([](const SimRecord& r) { return r.truth.defl_f; }), 1e-4);
  EXPECT_LT(worst([](const SimRecord& r) { return r.truth.defl_r; }), 1e-4);
  EXPECT_LT(worst([](const SimRecord& r) { return r.truth.zs_ddot; }), 1e-4);
  EXPECT_LT(worst([](const SimRecord& r) { return r.truth.tire_load_f; }), 1e-4);
  EXPECT_LT(worst([](const SimRecord& r) { return r.u[0]; }), 1e-4);
  // The fault matters at all: alone it deflects the suspension by a sizeable fraction of the road.
  const double ratio = fault_only.metrics.rms.at("defl_f") / st.cases.at("I_nofault").metrics.rms.at("defl_f");
  EXPECT_GT(ratio, 0.3);
  EXPECT_LT(ratio, 0.8);
}
