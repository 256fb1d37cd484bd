// The exact plant integrator (plant.integrator exact): the augmented-matrix exponential against
// closed forms, the plant against CVODE at tight tolerances (random road with the rear delayed,
// the bump, ramp, loss and stuck faults, the actuator lag), refusal of nonlinear plants, no
// allocation in a step.
#include <gtest/gtest.h>

#include <cmath>

#include "aftc/runtime/exact_integrator.hpp"
#include "aftc/runtime/plant_core.hpp"
#include "../alloc_counter.hpp"

using namespace aftc;

namespace {
const HalfCarModel& model() {
  static const HalfCarModel m = build_halfcar_model(VehicleParams{});
  return m;
}

PlantConfig with(PlantIntegrator i) {
  PlantConfig c;
  c.integrator = i;
  c.tolerances.relative = 1e-11;
  c.tolerances.absolute = 1e-14;
  return c;
}

/// Runs both integrators on the same commands and returns the largest deviation of state and
/// measurement relative to the largest magnitude of either seen.
double deviation(const RoadConfig& rc, const std::vector<FaultEvent>& faults, PlantConfig cfg, double duration_s) {
  const RoadProfile road(rc, duration_s);
  cfg.tolerances = with(PlantIntegrator::Cvode).tolerances;  // the reference at tight tolerances
  cfg.integrator = PlantIntegrator::Cvode;
  PlantCore cvode(model(), cfg, road, faults);
  cfg.integrator = PlantIntegrator::Exact;
  PlantCore exact(model(), cfg, road, faults);
  double worst = 0, scale = 1e-12;
  const long n = std::lround(duration_s * 1000);
  for (long k = 0; k < n; ++k) {
    const std::array<double, 2> u{400.0 * std::sin(0.02 * k), -300.0 * std::cos(0.017 * k)};
    EXPECT_TRUE(cvode.step(u, k * 1e-3, (k + 1) * 1e-3));
    EXPECT_TRUE(exact.step(u, k * 1e-3, (k + 1) * 1e-3));
    for (int i = 0; i < kStates; ++i) {
      scale = std::max(scale, std::abs(cvode.truth().x[i]));
      worst = std::max(worst, std::abs(cvode.truth().x[i] - exact.truth().x[i]));
    }
    for (int i = 0; i < kMeasurements; ++i) {
      scale = std::max(scale, std::abs(cvode.measurement()[i]));
      worst = std::max(worst, std::abs(cvode.measurement()[i] - exact.measurement()[i]));
    }
  }
  return worst / scale;
}
}  // namespace

TEST(ExactIntegrator, AffineInputOnAScalarSystemIsExact) {
  // z' = -a z + b w, w(s) = w0 + (w1 - w0) s/h:  z(h) = e^{-ah} z0 + b [w0 (1 - e^{-ah})/a
  //   + (w1 - w0) (h - (1 - e^{-ah})/a) / (a h)]
  const double a = 30.0, b = 2.0, h = 0.004, z0 = 0.7, w0 = 1.5, w1 = -0.5;
  ExactIntegrator ex(1, 1);
  ExactIntegrator::StateMatrix A(1, 1);
  A << -a;
  ExactIntegrator::InputMatrix B(1, 1);
  B << b;
  ex.set_system({0, 0}, A, B);
  ExactIntegrator::Vector z(1);
  z << z0;
  ExactIntegrator::InputVector v0(1), v1(1);
  v0 << w0;
  v1 << w1;
  ex.advance(h, h, v0, v1, z);
  const double e = std::exp(-a * h), g = (1 - e) / a;
  const double expected = e * z0 + b * (w0 * g + (w1 - w0) * (h - g) / (a * h));
  EXPECT_NEAR(z(0), expected, 1e-15);
  // Same interval again (a sum of times off by rounding): the cached discretization.
  ex.advance(h * (1 + 1e-13), 1.0, v0, v1, z);
  EXPECT_EQ(ex.exponentials(), 1);
  EXPECT_EQ(ex.steps(), 2);
}

TEST(ExactIntegrator, AgreesWithCvodeOnTheRandomRoadWithTheRearDelayed) {
  RoadConfig rc;
  rc.type = "random";
  rc.speed_m_s = 19.0;
  rc.rear_delayed = true;  // 2.7 m / 19 m/s: the rear's kinks fall inside the steps
  const std::vector<FaultEvent> faults{{0.3, Actuator::Both, FaultKind::Ramp, 400.0, ""},
                                       {0.9, Actuator::Front, FaultKind::Loss, 0.4, ""},
                                       {1.3, Actuator::Rear, FaultKind::Stuck, 0.0, ""}};
  EXPECT_LT(deviation(rc, faults, PlantConfig{}, 2.0), 1e-7);
}

TEST(ExactIntegrator, AgreesWithCvodeOnTheBumpStartingMidStep) {
  RoadConfig rc;
  rc.type = "bump";
  rc.speed_m_s = 12.5;
  rc.bump_start_s = 0.1005;
  EXPECT_LT(deviation(rc, {{0.2503, Actuator::Both, FaultKind::Offset, 150.0, ""}}, PlantConfig{}, 1.0), 1e-7);
}

TEST(ExactIntegrator, AgreesWithCvodeWithTheActuatorLagAndFaults) {
  RoadConfig rc;
  rc.type = "random";
  rc.speed_m_s = 20.0;
  PlantConfig cfg;
  cfg.actuator_lag = true;
  cfg.actuator_time_constant_s = 0.005;
  const std::vector<FaultEvent> faults{{0.2, Actuator::Front, FaultKind::Loss, 0.5, ""},
                                       {0.4, Actuator::Rear, FaultKind::Ramp, -800.0, ""},
                                       {0.7, Actuator::Front, FaultKind::Stuck, 0.0, ""},
                                       {0.9, Actuator::Both, FaultKind::Clear, 0.0, ""}};
  EXPECT_LT(deviation(rc, faults, cfg, 1.2), 1e-7);
}

TEST(ExactIntegrator, RefusesANonlinearPlantOrContinuousFeedback) {
  PlantConfig c = with(PlantIntegrator::Exact);
  c.saturation = true;
  try {
    validate_plant_config(c);
    FAIL() << "saturation accepted";
  } catch (const InvalidSetting& e) {
    EXPECT_EQ(e.field(), "integrator");
    EXPECT_NE(std::string(e.reason()).find("saturation"), std::string::npos);
  }
  c.saturation = false;
  c.tyre_liftoff = true;
  EXPECT_THROW(validate_plant_config(c), InvalidSetting);
  c.tyre_liftoff = false;
  EXPECT_NO_THROW(validate_plant_config(c));
  struct Zero final : ContinuousFeedback {
    int states() const noexcept override { return 1; }
    void output(const double*, const double*, double* u) const noexcept override { u[0] = u[1] = 0; }
    void derivative(const double*, const double*, const double*, double* d) const noexcept override { d[0] = 0; }
  } feedback;
  const RoadProfile road(RoadConfig{}, 1.0);
  EXPECT_THROW(PlantCore(model(), c, road, {}, &feedback), InvalidSetting);
}

TEST(ExactIntegrator, StepDoesNotAllocate) {
  AFTC_SKIP_UNLESS_MALLOC_COUNTED();
  RoadConfig rc;
  rc.type = "random";
  rc.speed_m_s = 19.0;
  rc.rear_delayed = true;
  const RoadProfile road(rc, 2.0);
  PlantCore plant(model(), with(PlantIntegrator::Exact), road, {{0.05, Actuator::Both, FaultKind::Ramp, 100.0, ""}});
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(plant.step({0, 0}, k * 1e-3, (k + 1) * 1e-3));  // the pieces' exponentials
  test::AllocationCounter counter;
  for (int k = 10; k < 400; ++k) ASSERT_TRUE(plant.step({1.0 * k, -1.0 * k}, k * 1e-3, (k + 1) * 1e-3));
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(plant.integrator_steps() > 400, true);  // the rear's kinks split the steps
}
