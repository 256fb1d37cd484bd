// The single-process reference run: the continuous loop (Controller I and the observer
// integrated with the plant), run_case in both time modes, the metrics of a case, the rates.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "aftc/runtime/observer_core.hpp"
#include "aftc/sim/simulation.hpp"
#include "../alloc_counter.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::paper_design;

TEST(ContinuousLoop, RightHandSideIsExactAndDoesNotAllocate) {
  // The continuous mode's feedback, called from the CVODE right-hand side: u = Cc xc + Dc y -
  // w M f_hat and the controller/observer derivatives, without a heap allocation.
  const DesignResult& d = paper_design();
  ContinuousLoop loop(d, ControllerType::II);
  ASSERT_EQ(loop.states(), 12 + kAugmentedStates);
  loop.set_compensation_weight(0.5);
  std::array<double, 22> xf{};
  for (int i = 0; i < 22; ++i) xf[i] = 0.01 * (i + 1) * (i % 2 ? -1 : 1);
  const std::array<double, 4> y{0.02, -0.01, 0.003, -0.002};
  std::array<double, 2> u{};
  std::array<double, 22> dxf{};
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 100; ++k) {
      loop.output(xf.data(), y.data(), u.data());
      loop.derivative(xf.data(), y.data(), u.data(), dxf.data());
    }
    allocations = counter.count();
  }
  const Eigen::Map<const Vector> xc(xf.data(), 12), s_hat(xf.data() + 12, kAugmentedStates), yv(y.data(), 4);
  const Vector u_ref = d.K.Cc * xc + d.K.Dc * yv - 0.5 * d.M * s_hat.tail(2);
  EXPECT_NEAR(u[0], u_ref(0), 1e-9 * (1 + std::abs(u_ref(0))));
  EXPECT_NEAR(u[1], u_ref(1), 1e-9 * (1 + std::abs(u_ref(1))));
  const AugmentedFaultModel aug = build_augmented_fault_model(build_halfcar_model(d.config.vehicle), d.M);
  const StateSpace obs = observer_state_space(aug, d.L);
  Vector in(6);
  in << u[0], u[1], yv;
  Vector dx_ref(22);
  dx_ref << d.K.Ac * xc + d.K.Bc * yv, obs.A * s_hat + obs.B * in;
  for (int i = 0; i < 22; ++i) EXPECT_NEAR(dxf[i], dx_ref(i), 1e-9 * (1 + std::abs(dx_ref(i)))) << i;
  AFTC_SKIP_UNLESS_MALLOC_COUNTED();  // the exactness above is checked everywhere
  EXPECT_EQ(allocations, 0);
  // Passive: no command at all.
  ContinuousLoop passive(d, ControllerType::Passive);
  passive.output(xf.data(), y.data(), u.data());
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(u[1], 0.0);
}

TEST(ContinuousLoop, ContinuousPlantStepsDoNotAllocate) {
  AFTC_SKIP_UNLESS_MALLOC_COUNTED();
  // A continuous-mode run step (plant + loop integrated together by CVODE) after the first.
  const DesignResult& d = paper_design();
  ContinuousLoop loop(d, ControllerType::II);
  loop.set_compensation_weight(1.0);
  RoadConfig rc;
  rc.type = "bump";
  const RoadProfile road(rc, 1.0);
  PlantCore plant(build_halfcar_model(d.config.vehicle), PlantConfig{}, road,
                  {{0.05, Actuator::Both, FaultKind::Ramp, 100.0, ""}}, &loop);
  ASSERT_TRUE(plant.step_continuous(0.0, 1e-3));
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (int k = 1; k < 300; ++k) {  // restarted (odd k) and going on across the record (even k)
      ASSERT_TRUE(plant.step_continuous(k * 1e-3, (k + 1) * 1e-3, k % 2 == 1 || loop.settings_changed()));
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(plant.integrator_steps(), 0);
  EXPECT_NE(plant.truth().u_cmd[0], 0.0);  // the loop really commanded the actuators
}

TEST(ContinuousLoop, SettingsChangeOnlyWhenWhatTheRightHandSideReadsChanges) {
  const DesignResult& d = paper_design();
  ContinuousLoop loop(d, ControllerType::II);
  EXPECT_TRUE(loop.settings_changed());  // the first: the integration starts
  EXPECT_FALSE(loop.settings_changed());
  loop.set_compensation_weight(0.5);
  EXPECT_TRUE(loop.settings_changed());
  loop.set_compensation_weight(0.5);
  EXPECT_FALSE(loop.settings_changed());
  loop.set_stuck_force({0.0, 120.0});
  EXPECT_TRUE(loop.settings_changed());
  EXPECT_FALSE(loop.settings_changed());
  // The reconfigured law: unchanged while Controller II is unchanged, a change once it is not.
  IsolationConfig iso;
  iso.enabled = true;
  Reconfiguration r(iso, 1000.0);
  loop.set_reconfiguration(&r);
  EXPECT_FALSE(loop.settings_changed());  // a law that leaves Controller II as it is
  IsolationState stuck;
  stuck.kind = IsolatedKind::Stuck;
  stuck.stuck_force_n = 300.0;
  r.update(IsolationState{}, stuck, {10.0, 20.0}, {0.0, 0.0});
  EXPECT_TRUE(loop.settings_changed());
}

// Continuous mode on a smooth road (the paper's bump) integrates across the records: at the
// default tolerances its RMS agree with a converged run (rtol 1e-10) within 1e-5 relative.
// (Restarting CVODE at every 1 ms record, where nothing jumps, left errors of ~1.4e-4.)
TEST(RunCase, ContinuousOnASmoothRoadAgreesWithConvergedCvode) {
  Scenario s;
  s.duration_s = 3.0;
  s.road.type = "bump";
  s.time_mode = TimeMode::Continuous;
  const SimCase c{"I_nofault", ControllerType::I, false, CompensationMode::Auto};
  const CaseResult r = run_case(s, paper_design(), c);
  s.plant.tolerances.relative = 1e-10;
  s.plant.tolerances.absolute = 1e-13;
  s.plant.tolerances.max_steps_per_call = 10000000;
  const CaseResult converged = run_case(s, paper_design(), c);
  ASSERT_EQ(r.status, 0);
  ASSERT_EQ(converged.status, 0);
  ASSERT_FALSE(converged.metrics.rms.empty());
  for (const auto& [name, value] : converged.metrics.rms) {
    if (std::abs(value) < 1e-9) continue;
    EXPECT_NEAR(r.metrics.rms.at(name), value, 1e-5 * std::abs(value)) << name;
  }
}

TEST(RunCase, StopsAtTheNextStepWhenAskedInBothTimeModes) {
  Scenario s;
  s.duration_s = 1.0;
  s.road.type = "bump";
  const SimCase c{"II_fault", ControllerType::II, true, CompensationMode::Auto};
  const std::atomic<bool> stop{true}, go{false};
  for (TimeMode mode : {TimeMode::Sampled, TimeMode::Continuous}) {
    s.time_mode = mode;
    const CaseResult stopped = run_case(s, paper_design(), c, &stop);
    EXPECT_TRUE(stopped.interrupted);
    EXPECT_EQ(stopped.status, 0);
    EXPECT_TRUE(stopped.records.empty());
    const CaseResult full = run_case(s, paper_design(), c, &go);
    EXPECT_FALSE(full.interrupted);
    EXPECT_EQ(full.records.size(), 1000u);
  }
}

namespace {
SimRecord record_at(int k, double rate_hz) {
  SimRecord r;
  r.t = k / rate_hz;
  return r;
}
}  // namespace

TEST(RunCase, SampledModeStepsTheCoresAsTheComponentsDo) {
  // The same loop written out here: controller on (y_k, f_hat_k), plant over [kT, (k+1)T], then
  // the observer on (y_k, u_k). The run must record exactly these numbers.
  Scenario s;
  s.duration_s = 0.3;
  s.road.type = "bump";
  s.faults = {{0.05, Actuator::Front, FaultKind::Offset, 150.0, ""}};
  s.diagnosis.confirm_samples = 1;
  const SimCase c{"II_fault", ControllerType::II, true, CompensationMode::Auto};
  const CaseResult r = run_case(s, paper_design(), c);
  ASSERT_EQ(r.status, 0);
  ASSERT_EQ(r.records.size(), 300u);

  const DesignResult& d = paper_design();
  const RoadProfile road(s.road, s.duration_s);
  PlantCore plant(build_halfcar_model(d.config.vehicle), s.plant, road, s.faults);
  ObserverCore observer(d, 1000.0);
  ControllerCore controller(d, 1000.0, s.diagnosis, ControllerType::II, CompensationMode::Auto);
  std::array<double, 4> y = plant.measurement();
  double residual = 0;
  bool detected_once = false;
  for (int k = 0; k < 300; ++k) {
    ControllerInput in;
    in.y = y;
    in.f_hat = observer.f_hat();
    in.residual_norm = residual;
    ControllerOutput out;
    ASSERT_TRUE(controller.step(in, k * 1e-3, out));
    (void)plant.step(out.u, k * 1e-3, (k + 1) * 1e-3);
    const SimRecord& rec = r.records[k];
    ASSERT_EQ(rec.t, k * 1e-3) << k;
    ASSERT_EQ(rec.y, y) << k;
    ASSERT_EQ(rec.u, out.u) << k;
    ASSERT_EQ(rec.uN, out.uN) << k;
    ASSERT_EQ(rec.uC, out.uC) << k;
    ASSERT_EQ(rec.f_hat, in.f_hat) << k;
    ASSERT_EQ(rec.detected, out.fault_detected) << k;
    ASSERT_EQ(rec.truth.force, plant.truth().force) << k;
    // The true fault in fault units: 150 N / 50 N on the front actuator from 0.05 s.
    if (k < 50) {
      EXPECT_EQ(rec.f_true[0], 0.0) << k;
    } else if (k > 50) {
      EXPECT_NEAR(rec.f_true[0], 3.0, 1e-9) << k;
    }
    EXPECT_EQ(rec.f_true[1], 0.0) << k;
    detected_once = detected_once || rec.detected;
    ObserverOutput o;
    ASSERT_TRUE(observer.step(y, out.u, o));
    residual = o.residual_norm;
    y = plant.measurement();
  }
  EXPECT_TRUE(detected_once);  // the 3-unit offset is found within the 0.25 s after it
}

TEST(RunCase, RecordRateAndPassiveCase) {
  Scenario s;
  s.duration_s = 0.5;
  s.road.type = "bump";
  // Recording slower than the loop: every second loop step.
  s.record_rate_hz = 500.0;
  const SimCase passive{"passive", ControllerType::Passive, false, CompensationMode::Auto};
  const CaseResult slow = run_case(s, paper_design(), passive);
  ASSERT_EQ(slow.status, 0);
  ASSERT_EQ(slow.records.size(), 250u);
  for (std::size_t i = 0; i < slow.records.size(); ++i) {
    ASSERT_NEAR(slow.records[i].t, 2e-3 * i, 1e-12) << i;
    ASSERT_EQ(slow.records[i].u, (std::array<double, 2>{0.0, 0.0})) << i;  // passive: no force
  }
  EXPECT_EQ(slow.metrics.rms.at("u_f"), 0.0);
  EXPECT_GT(slow.metrics.rms.at("zs_ddot"), 0.0);  // the bump moves the car
  EXPECT_EQ(slow.metrics.detection_delay_s, -1.0);  // no fault
  // Recording faster: two records per loop step, the command held over both.
  s.record_rate_hz = 2000.0;
  const SimCase one{"I_nofault", ControllerType::I, false, CompensationMode::Auto};
  const CaseResult fast = run_case(s, paper_design(), one);
  ASSERT_EQ(fast.status, 0);
  ASSERT_EQ(fast.records.size(), 1000u);
  for (std::size_t i = 0; i + 1 < fast.records.size(); i += 2) {
    ASSERT_NEAR(fast.records[i + 1].t - fast.records[i].t, 5e-4, 1e-12) << i;
    ASSERT_EQ(fast.records[i].u, fast.records[i + 1].u) << i;
  }
  EXPECT_GT(fast.metrics.rms.at("u_f"), 0.0);
}

TEST(RunCase, InconsistentRatesAreRefused) {
  Scenario s;
  s.duration_s = 0.1;
  s.record_rate_hz = 300.0;  // 1000 / 300 is not an integer
  const SimCase c{"I_nofault", ControllerType::I, false, CompensationMode::Auto};
  try {
    run_case(s, paper_design(), c);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("record_rate_hz"), std::string::npos) << e.what();
  }
}

TEST(ContinuousLoop, RefusesGainsOfTheWrongShape) {
  DesignResult l = paper_design();
  l.L = Matrix::Zero(9, 4);
  EXPECT_THROW(ContinuousLoop(l, ControllerType::II), std::invalid_argument);
  DesignResult k = paper_design();
  k.K = Controller::zeros(10, 4, 2);  // any order n, with matrices that fit together
  EXPECT_EQ(ContinuousLoop(k, ControllerType::I).states(), 20);
  k.K.Cc = Matrix::Zero(2, 9);
  EXPECT_THROW(ContinuousLoop(k, ControllerType::I), std::invalid_argument);
  DesignResult d = paper_design();  // a discrete Controller I has no continuous form to run
  d.K_discrete = DiscreteController{1000.0, Matrix::Zero(0, 0), Matrix::Zero(0, 4), Matrix::Zero(2, 0), Matrix::Zero(2, 4)};
  EXPECT_THROW(ContinuousLoop(d, ControllerType::I), std::invalid_argument);
  DesignResult m = paper_design();
  m.M = Matrix::Identity(3, 3);
  EXPECT_THROW(ContinuousLoop(m, ControllerType::II), std::invalid_argument);
  EXPECT_EQ(ContinuousLoop(paper_design(), ControllerType::I).states(), 22);
  // With the single-actuator takeover: both controllers' states too; without them in the gains, refused.
  EXPECT_EQ(ContinuousLoop(paper_design(), ControllerType::II, true).states(), 46);
  DesignResult none = paper_design();
  none.single_actuator[1] = Controller{};
  EXPECT_THROW(ContinuousLoop(none, ControllerType::II, true), std::invalid_argument);
}

TEST(CaseMetrics, ComputedFromTheRecords) {
  // 100 records at 1 kHz: zs'' alternating +-2, u_f = 3, a front fault of 1 unit from record 10
  // estimated 0.1 high, detected from record 15, compensation on for the last 25.
  std::vector<SimRecord> r;
  for (int k = 0; k < 100; ++k) {
    SimRecord s = record_at(k, 1000.0);
    s.truth.zs_ddot = k % 2 ? 2.0 : -2.0;
    s.truth.defl_f = k == 40 ? -0.05 : 0.01;
    s.u = {3.0, 0.0};
    s.f_true = {k >= 10 ? 1.0 : 0.0, 0.0};
    s.f_hat = {s.f_true[0] + 0.1, 0.0};
    s.detected = k >= 15;
    s.compensation_on = k >= 75;
    r.push_back(s);
  }
  const CaseMetrics m = compute_metrics(r, 1000.0);
  ASSERT_EQ(m.rms.size(), kIndicatorNames.size());
  for (const std::string& name : kIndicatorNames) {
    EXPECT_EQ(m.rms.count(name), 1u) << name;
    EXPECT_EQ(m.peak.count(name), 1u) << name;
  }
  EXPECT_DOUBLE_EQ(m.rms.at("zs_ddot"), 2.0);
  EXPECT_DOUBLE_EQ(m.peak.at("zs_ddot"), 2.0);
  EXPECT_DOUBLE_EQ(m.rms.at("u_f"), 3.0);
  EXPECT_EQ(m.rms.at("u_r"), 0.0);
  EXPECT_DOUBLE_EQ(m.peak.at("defl_f"), 0.05);
  EXPECT_NEAR(m.rms.at("defl_f"), std::sqrt((99 * 1e-4 + 0.0025) / 100), 1e-15);
  EXPECT_NEAR(m.fault_front.rms_true, std::sqrt(0.9), 1e-12);
  EXPECT_NEAR(m.fault_front.rms_error, 0.1, 1e-12);
  EXPECT_EQ(m.fault_rear.rms_true, 0.0);
  EXPECT_NEAR(m.detection_delay_s, 0.005, 1e-12);
  EXPECT_DOUBLE_EQ(m.compensation_on_fraction, 0.25);
  EXPECT_GT(m.comfort.wk_rms, 0.0);
  // No records: zeros, not detected.
  const CaseMetrics none = compute_metrics({}, 1000.0);
  EXPECT_EQ(none.rms.at("zs_ddot"), 0.0);
  EXPECT_EQ(none.compensation_on_fraction, 0.0);
  EXPECT_LT(none.detection_delay_s, 0.0);
}
