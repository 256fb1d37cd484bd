// Controller core: diagnosis hysteresis, modes and compensation, bumpless fade, bad input, and
// no allocation on the real-time path (stepped together with the observer core, as they run).
#include <gtest/gtest.h>

#include <cmath>

#include "aftc/runtime/controller_core.hpp"
#include "aftc/runtime/observer_core.hpp"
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
