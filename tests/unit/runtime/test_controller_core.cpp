// Controller core: diagnosis hysteresis, modes and compensation, bumpless fade, bad input, and
// no allocation on the real-time path (stepped together with the observer core, as they run).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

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
  EXPECT_THROW(FaultDiagnosis(bad, 1000.0), InvalidSetting);
}

TEST(ControllerCore, ModesAndCompensation) {
  DiagnosisConfig c;
  c.confirm_samples = 1;
  ControllerInput in;
  in.f_hat = {2.0, -1.0};
  ControllerOutput out;
  ControllerCore passive(paper_design(), 1000.0, c, ControllerType::Passive);
  in.y = {0.1, 0.0, 0.01, 0.0};
  ASSERT_TRUE(passive.step(in, 0.0, out));
  ASSERT_TRUE(passive.step(in, 0.001, out));
  EXPECT_EQ(out.u, (std::array<double, 2>{0, 0}));
  ControllerCore one(paper_design(), 1000.0, c, ControllerType::I);
  ASSERT_TRUE(one.step(in, 0.0, out));
  ASSERT_TRUE(one.step(in, 0.001, out));
  EXPECT_EQ(out.uC, (std::array<double, 2>{0, 0}));
  EXPECT_NE(out.uN[0], 0.0);
  ControllerCore two(paper_design(), 1000.0, c, ControllerType::II);
  ASSERT_TRUE(two.step(in, 0.0, out));
  EXPECT_TRUE(out.compensation_on);
  EXPECT_DOUBLE_EQ(out.uC[0], -100.0);  // -M f_hat, M = 50 I
  EXPECT_DOUBLE_EQ(out.uC[1], 50.0);
  EXPECT_DOUBLE_EQ(out.u[0], out.uN[0] + out.uC[0]);
  two.set_mode(CompensationMode::Off);
  ASSERT_TRUE(two.step(in, 0.001, out));
  EXPECT_FALSE(out.compensation_on);
  EXPECT_EQ(out.uC, (std::array<double, 2>{0, 0}));
  in.f_hat = {0.0, 0.0};
  two.set_mode(CompensationMode::On);
  ASSERT_TRUE(two.step(in, 0.002, out));
  EXPECT_TRUE(out.compensation_on);
  in.estimate_valid = false;  // a lost observer: never compensate
  ASSERT_TRUE(two.step(in, 0.003, out));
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
  ASSERT_TRUE(k.step(in, 0.0, out));
  EXPECT_NEAR(out.compensation_weight, 0.1, 1e-12);
  EXPECT_NEAR(out.uC[0], -5.0, 1e-9);
  for (int i = 1; i < 10; ++i) ASSERT_TRUE(k.step(in, i * 1e-3, out));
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
  ASSERT_TRUE(a.step(good, 0, oa));
  ASSERT_TRUE(b.step(good, 0, ob));
  EXPECT_FALSE(a.step(bad, 0.001, oa));
  ASSERT_TRUE(a.step(good, 0.001, oa));
  ASSERT_TRUE(b.step(good, 0.001, ob));
  EXPECT_EQ(oa.u, ob.u);
}

TEST(Cores, StepsDoNotAllocate) {
  AFTC_SKIP_UNLESS_MALLOC_COUNTED();
  ObserverCore obs(paper_design(), 1000.0);
  ControllerCore ctrl(paper_design(), 1000.0, DiagnosisConfig{});
  ControllerInput in;
  ControllerOutput out;
  ObserverOutput oo;
  test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    in.y = {0.01 * k, 0.0, 0.001, -0.001};
    in.f_hat = obs.f_hat();
    ASSERT_TRUE(ctrl.step(in, k * 1e-3, out));
    ASSERT_TRUE(obs.step(in.y, out.u, oo));
  }
  EXPECT_EQ(counter.count(), 0);
}

TEST(ControllerCore, ControllerIIsTheExactlyDiscretizedK) {
  // uN_k = Cd xc_k + Dd y_k, xc_{k+1} = Ad xc_k + Bd y_k with (Ad, Bd) the ZOH of K at 1 kHz,
  // recomputed here; a passive core commands nothing at all.
  const DesignResult& d = paper_design();
  const DiscreteStateSpace k = discretize_zoh(d.K.as_state_space(), 1e-3);
  ControllerCore one(d, 1000.0, DiagnosisConfig{}, ControllerType::I);
  ControllerCore passive(d, 1000.0, DiagnosisConfig{}, ControllerType::Passive);
  Vector xc = Vector::Zero(12);
  for (int step = 0; step < 200; ++step) {
    ControllerInput in;
    in.y = {0.05 * std::sin(0.07 * step), 0.01 * std::cos(0.03 * step), 0.002 * step / 200.0, -0.001};
    in.f_hat = {3.0, -3.0};  // large, but Controller I never compensates
    Vector y(4);
    y << in.y[0], in.y[1], in.y[2], in.y[3];
    const Vector uN = k.C * xc + k.D * y;
    xc = k.Ad * xc + k.Bd * y;
    ControllerOutput out, out_passive;
    ASSERT_TRUE(one.step(in, step * 1e-3, out));
    ASSERT_TRUE(passive.step(in, step * 1e-3, out_passive));
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(out.uN[i], uN(i), 1e-9 * (1 + std::abs(uN(i)))) << step;
      EXPECT_EQ(out.u[i], out.uN[i]) << step;
      EXPECT_EQ(out.uC[i], 0.0) << step;
      EXPECT_EQ(out_passive.u[i], 0.0) << step;
    }
    EXPECT_FALSE(out.compensation_on);
    EXPECT_EQ(out.compensation_weight, 0.0);
  }
}

TEST(ControllerCore, ResidualSignalDrivesTheDiagnosis) {
  // signal: residual: |f_hat| is ignored, the scaled residual decides.
  DiagnosisConfig c;
  c.signal = "residual";
  c.on_threshold = 2.0;
  c.off_threshold = 1.0;
  c.confirm_samples = 2;
  ControllerCore k(paper_design(), 1000.0, c, ControllerType::II, CompensationMode::Auto);
  ControllerInput in;
  in.f_hat = {10.0, 10.0};
  in.residual_norm = 0.5;
  ControllerOutput out;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(k.step(in, i * 1e-3, out));
  EXPECT_FALSE(out.fault_detected);
  EXPECT_EQ(out.uC[0], 0.0);
  in.residual_norm = 3.0;
  ASSERT_TRUE(k.step(in, 0.005, out));
  EXPECT_FALSE(out.fault_detected);  // one sample above: not yet confirmed
  ASSERT_TRUE(k.step(in, 0.006, out));
  EXPECT_TRUE(out.fault_detected);
  EXPECT_TRUE(out.compensation_on);
  EXPECT_DOUBLE_EQ(out.uC[0], -500.0);  // -M f_hat with the estimate's value, M = 50 I
  // A non-finite residual is bad input while the estimate is valid, ignored when it is not.
  in.residual_norm = std::nan("");
  EXPECT_FALSE(k.step(in, 0.007, out));
  in.estimate_valid = false;
  in.f_hat = {std::nan(""), 0.0};
  ASSERT_TRUE(k.step(in, 0.007, out));
  EXPECT_EQ(out.uC[0], 0.0);
  EXPECT_FALSE(out.compensation_on);
}

TEST(ControllerCore, FadeRampsTheWeightBothWaysAndResetStartsOver) {
  DiagnosisConfig c;
  c.confirm_samples = 1;
  c.release_s = 0.002;  // 2 samples
  c.fade_s = 0.004;     // 4 samples per full swing
  ControllerCore k(paper_design(), 1000.0, c, ControllerType::II, CompensationMode::Auto);
  ControllerInput in;
  in.f_hat = {1.0, 0.0};
  ControllerOutput out;
  const double up[] = {0.25, 0.5, 0.75, 1.0, 1.0};
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(k.step(in, i * 1e-3, out));
    EXPECT_NEAR(out.compensation_weight, up[i], 1e-12) << i;
    EXPECT_NEAR(out.uC[0], -50.0 * up[i], 1e-9) << i;
  }
  // The fault goes away: one sample below off_threshold still detected, then the fade down.
  in.f_hat = {0.0, 0.0};
  const double down[] = {1.0, 0.75, 0.5, 0.25, 0.0, 0.0};
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(k.step(in, (5 + i) * 1e-3, out));
    EXPECT_NEAR(out.compensation_weight, down[i], 1e-12) << i;
  }
  EXPECT_FALSE(out.fault_detected);
  // Reset forgets detection and weight.
  in.f_hat = {1.0, 0.0};
  ASSERT_TRUE(k.step(in, 0.011, out));
  EXPECT_GT(out.compensation_weight, 0.0);
  k.reset();
  in.f_hat = {0.0, 0.0};
  ASSERT_TRUE(k.step(in, 0.0, out));
  EXPECT_EQ(out.compensation_weight, 0.0);
  EXPECT_FALSE(out.fault_detected);
}

TEST(ControllerCore, TypeAndModeAreSwitchableAndNamed) {
  ControllerCore k(paper_design(), 1000.0, DiagnosisConfig{});
  EXPECT_EQ(k.type(), ControllerType::II);
  EXPECT_EQ(k.mode(), CompensationMode::Auto);
  k.set_type(ControllerType::Passive);
  k.set_mode(CompensationMode::Off);
  EXPECT_EQ(k.type(), ControllerType::Passive);
  EXPECT_EQ(k.mode(), CompensationMode::Off);
  EXPECT_STREQ(to_string(ControllerType::Passive), "passive");
  EXPECT_STREQ(to_string(ControllerType::I), "I");
  EXPECT_STREQ(to_string(ControllerType::II), "II");
  EXPECT_STREQ(to_string(CompensationMode::Auto), "auto");
  EXPECT_STREQ(to_string(CompensationMode::On), "on");
  EXPECT_STREQ(to_string(CompensationMode::Off), "off");
}

TEST(ControllerCore, BadSettingsNameTheField) {
  // Each broken rule is refused, naming the field.
  auto expect_refused = [](const DiagnosisConfig& c, const std::string& field) {
    try {
      FaultDiagnosis d(c, 1000.0);
      FAIL() << field;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  DiagnosisConfig c;
  c.signal = "innovation";
  expect_refused(c, "signal");
  c = DiagnosisConfig{};
  c.on_threshold = 0;
  expect_refused(c, "on_threshold");
  c = DiagnosisConfig{};
  c.off_threshold = c.on_threshold;  // must be strictly below
  expect_refused(c, "off_threshold");
  c = DiagnosisConfig{};
  c.confirm_samples = 0;
  expect_refused(c, "confirm_samples");
  c = DiagnosisConfig{};
  c.release_s = -0.1;
  expect_refused(c, "release_s");
  c = DiagnosisConfig{};
  c.fade_s = std::numeric_limits<double>::infinity();
  expect_refused(c, "fade_s");
  EXPECT_NO_THROW(FaultDiagnosis(DiagnosisConfig{}, 1000.0));
  EXPECT_THROW(FaultDiagnosis(DiagnosisConfig{}, 0.0), std::invalid_argument);
  // The core: a rate, and Controller I matrices that fit together (any order).
  EXPECT_THROW(ControllerCore(paper_design(), 0.0, DiagnosisConfig{}), std::invalid_argument);
  DesignResult small = paper_design();
  small.K = Controller::zeros(4, 4, 2);
  EXPECT_THROW(ControllerCore(small, 1000.0, DiagnosisConfig{}), std::invalid_argument);  // the 12-state conditioning
  small.K_conditioning = Matrix();
  EXPECT_NO_THROW(ControllerCore(small, 1000.0, DiagnosisConfig{}));
  small.K.Bc = Matrix::Zero(4, 3);
  EXPECT_THROW(ControllerCore(small, 1000.0, DiagnosisConfig{}), std::invalid_argument);
  // A discrete Controller I runs only at its own rate.
  DesignResult discrete = paper_design();
  const DiscreteStateSpace k = sampled_controller(discrete.K, 1000.0);
  discrete.K_discrete = DiscreteController{1000.0, k.Ad, k.Bd, k.C, k.D};
  EXPECT_NO_THROW(ControllerCore(discrete, 1000.0, DiagnosisConfig{}));
  EXPECT_THROW(ControllerCore(discrete, 500.0, DiagnosisConfig{}), std::invalid_argument);
}
