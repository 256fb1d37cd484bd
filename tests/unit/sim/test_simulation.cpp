// The single-process reference run: the continuous loop (Controller I and the observer
// integrated with the plant), run_case in both time modes, the metrics of a case, the rates.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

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
