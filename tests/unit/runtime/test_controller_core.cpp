// Observer and controller cores: sampled behaviour, diagnosis hysteresis, modes, bad input,
// and no allocation on the real-time path.
#include <gtest/gtest.h>

#include <cmath>

#include "aftc/runtime/controller_core.hpp"
#include "aftc/runtime/observer_core.hpp"
#include "aftc/design/observer_synthesis.hpp"
#include "aftc/sim/simulation.hpp"
#include "../alloc_counter.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::paper_design;

TEST(FaultDiagnosis, ThresholdWithHysteresis) {
  DiagnosisConfig c;
  c.on_threshold = 1.0;
  c.off_threshold = 0.5;
  c.confirm_samples = 3;
  c.release_s = 0.004;  // 4 samples at 1 kHz
  FaultDiagnosis d(c, 1000.0);
  EXPECT_FALSE(d.update(1.5));
  EXPECT_FALSE(d.update(1.5));
  EXPECT_TRUE(d.update(1.5));   // third consecutive sample above
  EXPECT_TRUE(d.update(0.7));   // between thresholds: stays on
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(d.update(0.1));
  EXPECT_FALSE(d.update(0.1));  // fourth sample below off_threshold
  EXPECT_FALSE(d.update(1.5));  // needs 3 again
  DiagnosisConfig bad = c;
  bad.off_threshold = 2.0;
  EXPECT_THROW(FaultDiagnosis(bad, 1000.0), std::invalid_argument);
}

TEST(ControllerCore, ModesAndCompensation) {
  DiagnosisConfig c;
  c.confirm_samples = 1;
  ControllerInput in;
  in.f_hat = {2.0, -1.0};
  ControllerOutput out;
  ControllerCore passive(paper_design(), 1000.0, c, ControllerType::Passive);
  in.y = {0.1, 0.0, 0.01, 0.0};
  passive.step(in, 0.0, out);
  passive.step(in, 0.001, out);
  EXPECT_EQ(out.u, (std::array<double, 2>{0, 0}));
  ControllerCore one(paper_design(), 1000.0, c, ControllerType::I);
  one.step(in, 0.0, out);
  one.step(in, 0.001, out);
  EXPECT_EQ(out.uC, (std::array<double, 2>{0, 0}));
  EXPECT_NE(out.uN[0], 0.0);
  ControllerCore two(paper_design(), 1000.0, c, ControllerType::II);
  two.step(in, 0.0, out);
  EXPECT_TRUE(out.compensation_on);
  EXPECT_DOUBLE_EQ(out.uC[0], -100.0);  // -M f_hat, M = 50 I
  EXPECT_DOUBLE_EQ(out.uC[1], 50.0);
  EXPECT_DOUBLE_EQ(out.u[0], out.uN[0] + out.uC[0]);
  two.set_mode(CompensationMode::Off);
  two.step(in, 0.001, out);
  EXPECT_FALSE(out.compensation_on);
  EXPECT_EQ(out.uC, (std::array<double, 2>{0, 0}));
  in.f_hat = {0.0, 0.0};
  two.set_mode(CompensationMode::On);
  two.step(in, 0.002, out);
  EXPECT_TRUE(out.compensation_on);
  in.estimate_valid = false;  // a lost observer: never compensate
  two.step(in, 0.003, out);
  EXPECT_FALSE(out.compensation_on);
}

TEST(ControllerCore, BumplessFade) {
  DiagnosisConfig c;
  c.confirm_samples = 1;
  c.fade_s = 0.01;  // 10 samples
  ControllerCore k(paper_design(), 1000.0, c, ControllerType::II, CompensationMode::On);
  ControllerInput in;
  in.f_hat = {1.0, 1.0};
  ControllerOutput out;
  k.step(in, 0.0, out);
  EXPECT_NEAR(out.compensation_weight, 0.1, 1e-12);
  EXPECT_NEAR(out.uC[0], -5.0, 1e-9);
  for (int i = 1; i < 10; ++i) k.step(in, i * 1e-3, out);
  EXPECT_NEAR(out.uC[0], -50.0, 1e-9);
}

TEST(ControllerCore, RejectsNonFiniteInputWithoutChangingState) {
  ControllerCore a(paper_design(), 1000.0, DiagnosisConfig{}, ControllerType::I);
  ControllerCore b(paper_design(), 1000.0, DiagnosisConfig{}, ControllerType::I);
  ControllerInput good;
  good.y = {0.2, 0.1, 0.01, -0.01};
  ControllerInput bad = good;
  bad.y[2] = std::nan("");
  ControllerOutput oa, ob;
  a.step(good, 0, oa);
  b.step(good, 0, ob);
  EXPECT_FALSE(a.step(bad, 0.001, oa));
  a.step(good, 0.001, oa);
  b.step(good, 0.001, ob);
  EXPECT_EQ(oa.u, ob.u);
}

TEST(ObserverCore, EstimatesAConstantOffsetFromSamples) {
  // Same plant/observer pairing as the cores run: y sampled, u held, offset f = [1, 2] units.
  const DesignResult& d = paper_design();
  const AugmentedFaultModel aug = build_augmented_fault_model(build_halfcar_model(d.config.vehicle), d.M);
  const DiscreteStateSpace plant = discretize_zoh(StateSpace{aug.Aef, aug.Bef, aug.Ce, Matrix::Zero(4, 2)}, 1e-3);
  ObserverCore obs(d, 1000.0);
  Vector s = Vector::Zero(10);
  s(8) = 1.0;
  s(9) = 2.0;
  ObserverOutput out;
  for (int k = 0; k < 3000; ++k) {
    const Vector y = aug.Ce * s;
    obs.step({y(0), y(1), y(2), y(3)}, {0.0, 0.0}, out);
    s = plant.Ad * s;
  }
  EXPECT_NEAR(out.f_hat[0], 1.0, 1e-3);
  EXPECT_NEAR(out.f_hat[1], 2.0, 1e-3);
  EXPECT_LT(out.residual_norm, 0.05);  // in units of eps_obs: a raw residual below 1e-5
  EXPECT_FALSE(obs.step({std::nan(""), 0, 0, 0}, {0, 0}, out));
}

TEST(Cores, StepsDoNotAllocate) {
  ObserverCore obs(paper_design(), 1000.0);
  ControllerCore ctrl(paper_design(), 1000.0, DiagnosisConfig{});
  ControllerInput in;
  ControllerOutput out;
  ObserverOutput oo;
  test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    in.y = {0.01 * k, 0.0, 0.001, -0.001};
    in.f_hat = obs.f_hat();
    ctrl.step(in, k * 1e-3, out);
    obs.step(in.y, out.u, oo);
  }
  EXPECT_EQ(counter.count(), 0);
}

TEST(AllocationCounter, SeesCAllocationsAndEigenDynamicStorage) {
  // The instrument of the no-allocation tests: without it they could not fail.
  if (!test::AllocationCounter::sees_malloc()) GTEST_SKIP() << "malloc is not counted on this C library";
  void* volatile p = nullptr;
  long c_alloc = 0, eigen = 0;
  {
    test::AllocationCounter counter;
    p = std::malloc(64);
    c_alloc = counter.count();
  }
  std::free(p);
  const Matrix A = Matrix::Identity(12, 12);
  const Vector x = Vector::Ones(12);
  double sum = 0;
  {
    test::AllocationCounter counter;
    const Vector y = A * x;  // dynamic-size temporary: heap via malloc, not operator new
    sum = y.sum();
    eigen = counter.count();
  }
  EXPECT_EQ(c_alloc, 1);
  EXPECT_GE(eigen, 1);
  EXPECT_DOUBLE_EQ(sum, 12.0);
}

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
  EXPECT_EQ(allocations, 0);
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
  // Passive: no command at all.
  ContinuousLoop passive(d, ControllerType::Passive);
  passive.output(xf.data(), y.data(), u.data());
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(u[1], 0.0);
}

TEST(ContinuousLoop, ContinuousPlantStepsDoNotAllocate) {
  // A continuous-mode run step (plant + loop integrated together by CVODE) after the first.
  const DesignResult& d = paper_design();
  ContinuousLoop loop(d, ControllerType::II);
  loop.set_compensation_weight(1.0);
  RoadConfig rc;
  rc.type = "bump";
  const RoadProfile road(rc, 1.0);
  PlantCore plant(build_halfcar_model(d.config.vehicle), PlantConfig{}, road,
                  {{0.05, Actuator::Both, FaultKind::Ramp, 100.0, ""}}, &loop);
  ASSERT_EQ(plant.step_continuous(0.0, 1e-3), 0);
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (int k = 1; k < 300; ++k) ASSERT_EQ(plant.step_continuous(k * 1e-3, (k + 1) * 1e-3), 0);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(plant.integrator_steps(), 0);
  EXPECT_NE(plant.truth().u_cmd[0], 0.0);  // the loop really commanded the actuators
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

TEST(ObserverCore, InputCorrectionIsExact) {
  // A late command the plant replaced by the held one: correcting the last step to the input
  // really applied gives the state of an observer that knew it from the start.
  ObserverCore right(paper_design(), 1000.0), corrected(paper_design(), 1000.0);
  ObserverOutput out;
  const std::array<double, 4> y{0.01, -0.002, 0.004, 0.003};
  right.step(y, {120.0, -80.0}, out);
  corrected.step(y, {500.0, 20.0}, out);
  corrected.correct_last_input({500.0, 20.0}, {120.0, -80.0});
  for (int k = 0; k < 5; ++k) {
    ObserverOutput a, b;
    right.step(y, {10.0, 10.0}, a);
    corrected.step(y, {10.0, 10.0}, b);
    EXPECT_NEAR(a.f_hat[0], b.f_hat[0], 1e-9 * (1 + std::abs(a.f_hat[0])));
    EXPECT_NEAR(a.f_hat[1], b.f_hat[1], 1e-9 * (1 + std::abs(a.f_hat[1])));
  }
}
