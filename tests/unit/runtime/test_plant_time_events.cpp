// Plant core: time comparisons with a tolerance. Bumps and fault events placed at many start
// times and speeds (seeded) never hand the integrator an interval shorter than the tolerance,
// in sampled and continuous steps; an event within the tolerance of a step end takes effect at
// that step end.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "aftc/runtime/plant_core.hpp"

using namespace aftc;

namespace {

const HalfCarModel& model() {
  static const HalfCarModel m = build_halfcar_model(VehicleParams{});
  return m;
}

/// A feedback-free "continuous" loop: zero command, no states (exercises step_continuous).
class ZeroFeedback final : public ContinuousFeedback {
 public:
  int states() const noexcept override { return 0; }
  void output(const double*, const double*, double* u) const noexcept override { u[0] = u[1] = 0; }
  void derivative(const double*, const double*, const double*, double*) const noexcept override {}
};

RoadConfig bump(double start_s, double speed_m_s) {
  RoadConfig r;
  r.type = "bump";
  r.bump_start_s = start_s;
  r.speed_m_s = speed_m_s;
  r.rear_delayed = true;
  return r;
}

}  // namespace

TEST(PlantTimeEvents, BumpsAndFaultsAtManyTimesNeverFailToIntegrate) {
  std::mt19937_64 rng(20261217);
  std::uniform_int_distribution<int> step_of(1, 400);
  std::uniform_real_distribution<double> speed_kmh(5.0, 130.0);
  std::uniform_real_distribution<double> rounding(-3e-16, 3e-16);
  const double T = 1e-3;
  for (int trial = 0; trial < 60; ++trial) {
    // Starts on step boundaries computed another way (a sum of periods), plus a rounding error:
    // the bump's end and the events then fall a few ulps off the plant's k T boundaries.
    double start = 0;
    for (int k = step_of(rng); k > 0; --k) start += T;
    const double v = speed_kmh(rng) / 3.6;
    const RoadProfile road(bump(start + rounding(rng), v), 1.0);
    std::vector<FaultEvent> faults;
    double t_event = 0;
    for (int k = step_of(rng); k > 0; --k) t_event += T;
    faults.push_back({t_event, Actuator::Front, FaultKind::Loss, 0.5, ""});
    faults.push_back({t_event * 1.1 + rounding(rng), Actuator::Rear, FaultKind::Offset, 120.0, ""});
    faults.push_back({std::nextafter(t_event * 1.3, 0.0), Actuator::Rear, FaultKind::Stuck, 0.0, ""});
    faults.push_back({t_event * 1.5, Actuator::Both, FaultKind::Clear, 0.0, ""});
    const bool continuous = trial % 2 == 1;
    ZeroFeedback feedback;
    PlantCore plant(model(), PlantConfig{}, road, faults, continuous ? &feedback : nullptr);
    const int steps = continuous ? 1000 : 1000;
    for (int k = 0; k < steps; ++k) {
      const Status s = continuous ? plant.step_continuous(k * T, (k + 1) * T)
                                  : plant.step({50.0, -50.0}, k * T, (k + 1) * T);
      ASSERT_TRUE(s) << "trial " << trial << (continuous ? " continuous" : " sampled") << ", step " << k
                     << ": " << s.reason << " (flag " << s.solver_flag << "), bump at " << start << " s, "
                     << v << " m/s, events from " << t_event << " s";
    }
  }
}

TEST(PlantTimeEvents, AnEventWithinTheToleranceOfAStepEndActsFromThatStepEnd) {
  const RoadProfile flat(RoadConfig{}, 1.0);
  const double T = 1e-3;
  const double boundary = 100 * T;  // 0.1
  // 1e-12 s before the boundary: no separate 1e-12 s interval, the offset acts from the boundary.
  PlantCore plant(model(), PlantConfig{}, flat, {{boundary - 1e-12, Actuator::Front, FaultKind::Offset, 300.0, ""}});
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(plant.step({0.0, 0.0}, k * T, (k + 1) * T));
  ASSERT_TRUE(plant.step({0.0, 0.0}, boundary, boundary + T));
  EXPECT_DOUBLE_EQ(plant.truth().force[0], 300.0);  // truth at t0 = boundary: the offset is on
  EXPECT_DOUBLE_EQ(plant.truth().t, boundary);
}

TEST(PlantTimeEvents, AStepShorterThanTheToleranceIsRefused) {
  const RoadProfile flat(RoadConfig{}, 1.0);
  PlantCore plant(model(), PlantConfig{}, flat, {});
  const Status s = plant.step({0.0, 0.0}, 0.0, kTimeToleranceS / 2);
  EXPECT_EQ(s.code, StatusCode::kInvalidInterval);
  EXPECT_TRUE(plant.step({0.0, 0.0}, 0.0, 1e-3));
}
