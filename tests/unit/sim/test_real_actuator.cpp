// The actuator in the model: a declared lag is not read as a fault, no command beyond the
// actuator's limits, and Controller I's anti-windup conditioning.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "aftc/design/anti_windup.hpp"
#include "aftc/model/state_space.hpp"
#include "aftc/runtime/controller_core.hpp"
#include "aftc/sim/simulation.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::comfort_design;
using aftc::test::paper_design;

namespace {

/// The paper's design with an actuator lag declared (the observer then models it).
DesignResult with_actuator(const DesignResult& d, double tau_s, double limit_n = 3000.0, double rate_n_s = 0.0) {
  DesignResult r = d;
  r.config.actuator.time_constant_s = tau_s;
  r.config.actuator.force_limit_n = limit_n;
  r.config.actuator.rate_limit_n_per_s = rate_n_s;
  return r;
}

/// Class C random road at 72 km/h, rear delayed, 4 s; the plant with the lag tau_s.
Scenario lagged_random(double tau_s) {
  Scenario s;
  s.duration_s = 4.0;
  s.road = aftc::test::class_c(72.0, true);
  s.plant.actuator_lag = tau_s > 0;
  if (tau_s > 0) s.plant.actuator_time_constant_s = tau_s;
  return s;
}

/// The paper bump at 45 km/h starting at start_s, duration_s long.
Scenario paper_bump(double duration_s, double start_s) {
  Scenario s;
  s.duration_s = duration_s;
  s.road.type = "bump";
  s.road.speed_m_s = 45.0 / 3.6;
  s.road.bump_start_s = start_s;
  return s;
}

double max_abs_f_hat(const CaseResult& r) {
  double m = 0;
  for (const SimRecord& s : r.records) m = std::max({m, std::abs(s.f_hat[0]), std::abs(s.f_hat[1])});
  return m;
}

}  // namespace

TEST(RealActuator, ADeclaredLagIsNotReadAsAFault) {
  const Scenario s = lagged_random(1.0 / 60);
  const SimCase healthy{"II_free", ControllerType::II, false, CompensationMode::Auto};
  // The lag in the plant only (the design's actuator ideal): the estimate reads it as a fault.
  const CaseResult mismatch = run_case(s, paper_design(), healthy);
  ASSERT_EQ(mismatch.status, 0);
  const double misread = max_abs_f_hat(mismatch);
  EXPECT_GT(misread, 0.5 * s.diagnosis.on_threshold);
  // Declared in the design: Controller I is designed behind the lag, and the observer runs behind
  // the actuator's model.
  const DesignResult& lagged = test::lagged_paper_design();
  ASSERT_EQ(lagged.K.Ac.rows(), kStates + 6);
  for (TimeMode mode : {TimeMode::Sampled, TimeMode::Continuous}) {
    Scenario m = s;
    m.time_mode = mode;
    const CaseResult declared = run_case(m, lagged, healthy);
    ASSERT_EQ(declared.status, 0) << to_string(mode);
    EXPECT_LT(max_abs_f_hat(declared), 0.5 * s.diagnosis.on_threshold) << to_string(mode);
    EXPECT_LT(max_abs_f_hat(declared), 0.1 * misread) << to_string(mode);
    EXPECT_EQ(declared.metrics.compensation_on_fraction, 0.0) << to_string(mode);
    for (int i = 0; i < 2; ++i) EXPECT_EQ(declared.metrics.isolation[i].kind, IsolatedKind::None) << to_string(mode);
  }
}

TEST(RealActuator, TheTrueFaultExcludesTheLag) {
  // No fault: the plant's equivalent fault is zero although the force lags the command.
  const CaseResult r = run_case(lagged_random(0.02), with_actuator(paper_design(), 0.02),
                                SimCase{"I_free", ControllerType::I, false, CompensationMode::Auto});
  ASSERT_EQ(r.status, 0);
  double lag_gap = 0;
  for (const SimRecord& s : r.records) {
    EXPECT_EQ(s.f_true[0], 0.0);
    EXPECT_EQ(s.f_true[1], 0.0);
    lag_gap = std::max(lag_gap, std::abs(s.truth.force[1] - s.truth.u_cmd[1]));
  }
  EXPECT_GT(lag_gap, 1.0);  // the lag is really there
}

TEST(RealActuator, NoCommandBeyondTheForceAndRateLimits) {
  const double limit = 400.0, rate = 20000.0, rate_hz = 1000.0;
  ControllerCore core(with_actuator(paper_design(), 0.0, limit, rate), rate_hz, DiagnosisConfig{}, ControllerType::I);
  ControllerInput in;
  ControllerOutput out;
  double last = 0;
  long limited = 0;
  for (int k = 0; k < 400; ++k) {
    const double phase = 2 * M_PI * 2.0 * k / rate_hz;  // large, fast heave and deflections
    in.y = {0.8 * std::sin(phase), 0.2 * std::cos(phase), 0.05 * std::sin(phase), -0.05 * std::sin(phase)};
    ASSERT_TRUE(core.step(in, k / rate_hz, out));
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE(std::abs(out.u[i]), limit);
      if (i == 1) {
        if (k > 0) {
          EXPECT_LE(std::abs(out.u[i] - last), rate / rate_hz * (1 + 1e-12));
        }
        last = out.u[i];
      }
      limited += out.limited[i] ? 1 : 0;
    }
  }
  EXPECT_GT(limited, 0);
  EXPECT_EQ(limited, core.limited_samples(0) + core.limited_samples(1));
  core.reset();
  EXPECT_EQ(core.limited_samples(0) + core.limited_samples(1), 0);
}

TEST(RealActuator, ARunCountsItsLimitedCommandsInBothTimeModes) {
  // A 150 N actuator on the paper bump: the commands are limited, each record says so, the case
  // counts them, and no applied command exceeds the limit.
  Scenario s = paper_bump(3.0, 0.5);
  const DesignResult weak = with_actuator(paper_design(), 0.0, 150.0);
  for (TimeMode mode : {TimeMode::Sampled, TimeMode::Continuous}) {
    s.time_mode = mode;
    const CaseResult r = run_case(s, weak, SimCase{"I_free", ControllerType::I, false, CompensationMode::Auto});
    ASSERT_EQ(r.status, 0) << to_string(mode);
    std::array<long, 2> counted{};
    for (const SimRecord& k : r.records) {
      for (int i = 0; i < 2; ++i) {
        EXPECT_LE(std::abs(k.u[i]), 150.0) << to_string(mode);
        counted[i] += k.limited[i] ? 1 : 0;
      }
    }
    EXPECT_GT(counted[0] + counted[1], 0) << to_string(mode);
    EXPECT_EQ(r.metrics.limited_samples, counted) << to_string(mode);
    const CaseResult free = run_case(s, paper_design(), SimCase{"I_free", ControllerType::I, false, CompensationMode::Auto});
    EXPECT_EQ(free.metrics.limited_samples[0] + free.metrics.limited_samples[1], 0) << to_string(mode);
  }
}

TEST(RealActuator, ConditioningIsHurwitzAndSilentWithoutALimit) {
  for (const DesignResult* d : {&paper_design(), &comfort_design(), &test::lagged_paper_design()}) {
    const AntiWindupGain g = design_anti_windup(d->K);
    EXPECT_LT(g.spectral_abscissa, 0);
    // The conditioning acts: the slowest mode recovers at least twice as fast as Controller I's own.
    EXPECT_LT(g.spectral_abscissa, 2 * spectral_abscissa(d->K.Ac));
    EXPECT_EQ(g.Lc.rows(), d->K.Ac.rows());
    ASSERT_EQ(d->K_conditioning.rows(), d->K.Ac.rows());
    // With nothing limited and nothing isolated, Controller I is bit for bit the unconditioned one.
    DesignResult plain = *d;
    plain.K_conditioning = Matrix();
    ControllerCore a(*d, 1000.0, DiagnosisConfig{}, ControllerType::I), b(plain, 1000.0, DiagnosisConfig{}, ControllerType::I);
    EXPECT_TRUE(a.conditioned());
    EXPECT_FALSE(b.conditioned());
    ControllerInput in;
    ControllerOutput oa, ob;
    for (int k = 0; k < 300; ++k) {
      in.y = {0.05 * std::sin(0.01 * k), 0.01 * std::cos(0.02 * k), 0.002 * std::sin(0.03 * k), 0.001};
      ASSERT_TRUE(a.step(in, k * 1e-3, oa));
      ASSERT_TRUE(b.step(in, k * 1e-3, ob));
      EXPECT_EQ(oa.u, ob.u);
    }
  }
  EXPECT_THROW(design_anti_windup(Controller::zeros(0, 4, 2)), std::invalid_argument);
}

TEST(RealActuator, AStuckActuatorLeavesEveryCommandWithinTheLimit) {
  // Comfort gains, rear actuator stuck in the middle of the paper bump until 6 s: every
  // command stays within the force limit, the paper's Controller II (compensating the stuck gap
  // through the stuck actuator) included, and the run stays finite.
  Scenario s = paper_bump(8.0, 1.0);
  s.faults = {FaultEvent{1.2, Actuator::Rear, FaultKind::Stuck, 0, ""}, FaultEvent{6.0, Actuator::Rear, FaultKind::Clear, 0, ""}};
  const double limit = comfort_design().config.actuator.force_limit_n;
  for (const SimCase& c : {SimCase{"I_fault", ControllerType::I, true, CompensationMode::Auto},
                           SimCase{"II_fault", ControllerType::II, true, CompensationMode::Auto},
                           SimCase{"IIpaper_fault", ControllerType::II, true, CompensationMode::Auto, false}}) {
    const CaseResult r = run_case(s, comfort_design(), c);
    ASSERT_EQ(r.status, 0) << c.name;
    double max_u = 0;
    for (const SimRecord& k : r.records) max_u = std::max({max_u, std::abs(k.u[0]), std::abs(k.u[1])});
    EXPECT_LE(max_u, limit) << c.name;
    EXPECT_TRUE(std::isfinite(r.metrics.rms.at("zs_ddot"))) << c.name;
    EXPECT_LT(r.metrics.peak.at("zs_ddot"), 10.0) << c.name << ": bounded (m/s^2)";
  }
}

TEST(RealActuator, ConditioningTakesOnlyTheCutOfControllerIsOwnCommand) {
  EXPECT_EQ(controller_i_deficit(0.0, -50.0), 0.0);      // the total is within the limits
  EXPECT_EQ(controller_i_deficit(-800.0, 0.0), 0.0);     // only the compensation was cut
  EXPECT_EQ(controller_i_deficit(-800.0, -200.0), -200.0);
  EXPECT_EQ(controller_i_deficit(-300.0, -500.0), -300.0);  // never more than the total cut
  EXPECT_EQ(controller_i_deficit(300.0, -200.0), 0.0);      // nor of the other sign
  EXPECT_EQ(controller_i_deficit(250.0, 250.0), 250.0);     // no compensation: the whole cut
}

TEST(RealActuator, ACompensationTheLimitCutsLeavesControllerIAsItIs) {
  // Controller II compensating an estimate far beyond what the actuator can give (as through a
  // stuck actuator before its isolation): the total command sits at the force limit, Controller
  // I's own part is within it, and Controller I's part stays bit for bit that of Controller I
  // alone. Controller I's own command beyond the limit is still conditioned.
  IsolationConfig no_isolation;
  no_isolation.enabled = false;
  for (const DesignResult* d : {&paper_design(), &comfort_design()}) {
    const double limit = d->config.actuator.force_limit_n;
    ControllerCore ii(*d, 1000.0, DiagnosisConfig{}, ControllerType::II, CompensationMode::On, no_isolation);
    ControllerCore i(*d, 1000.0, DiagnosisConfig{}, ControllerType::I, CompensationMode::Auto, no_isolation);
    ASSERT_TRUE(ii.conditioned());
    ControllerInput in, in_i;
    ControllerOutput o2, o1;
    long at_limit = 0;
    for (int k = 0; k < 500; ++k) {
      in.y = {0.05 * std::sin(0.01 * k), 0.01 * std::cos(0.02 * k), 0.002 * std::sin(0.03 * k), 0.001};
      in.f_hat = {-200.0, 150.0};  // fault units: uC = -M f_hat, many times the force limit
      in_i.y = in.y;
      ASSERT_TRUE(ii.step(in, k * 1e-3, o2));
      ASSERT_TRUE(i.step(in_i, k * 1e-3, o1));
      ASSERT_LT(std::abs(o1.u[0]), limit);
      ASSERT_LT(std::abs(o1.u[1]), limit);
      EXPECT_EQ(o2.uN, o1.uN) << k;
      at_limit += std::abs(o2.u[0]) == limit && std::abs(o2.u[1]) == limit;
    }
    EXPECT_EQ(at_limit, 500);
  }
  // Controller I's own command beyond a low limit: its state is conditioned (the next part differs).
  const DesignResult low = with_actuator(comfort_design(), 0.0, 20.0);
  DesignResult plain = low;
  plain.K_conditioning = Matrix();
  ControllerCore a(low, 1000.0, DiagnosisConfig{}, ControllerType::II, CompensationMode::On, no_isolation);
  ControllerCore b(plain, 1000.0, DiagnosisConfig{}, ControllerType::II, CompensationMode::On, no_isolation);
  ControllerInput in;
  ControllerOutput oa, ob;
  bool differs = false;
  for (int k = 0; k < 300 && !differs; ++k) {
    in.y = {0.5 * std::sin(0.01 * k), 0.1, 0.02, 0.01};
    in.f_hat = {0.1, -0.1};
    ASSERT_TRUE(a.step(in, k * 1e-3, oa));
    ASSERT_TRUE(b.step(in, k * 1e-3, ob));
    differs = oa.uN != ob.uN;
  }
  EXPECT_TRUE(differs);
}
