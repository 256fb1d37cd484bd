// Plant core (CVODE): analytic linear case, exact matrix-exponential integration of the
// half-car, optional realism (saturation, lag, lift-off, sensor noise), faults, no allocation.
#include <gtest/gtest.h>

#include <cmath>

#include "aftc/model/discretize.hpp"
#include "aftc/runtime/plant_core.hpp"
#include "../alloc_counter.hpp"

using namespace aftc;

namespace {
const HalfCarModel& model() {
  static const HalfCarModel m = build_halfcar_model(VehicleParams{});
  return m;
}
RoadProfile flat_road(double duration = 5.0) { return RoadProfile(RoadConfig{}, duration); }

PlantConfig tight() {
  PlantConfig c;
  c.tolerances.relative = 1e-11;
  c.tolerances.absolute = 1e-14;
  return c;
}
}  // namespace

TEST(PlantCore, MatchesExactMatrixExponential) {
  // Piecewise-constant forces on a flat road: the exact solution is the ZOH recursion.
  const RoadProfile road = flat_road();
  PlantCore plant(model(), tight(), road, {});
  const DiscreteStateSpace exact =
      discretize_zoh(StateSpace{model().A, model().B, model().C1, Matrix::Zero(4, 2)}, 1e-3);
  Vector x = Vector::Zero(8);
  double max_rel = 0;
  for (int k = 0; k < 2000; ++k) {
    const std::array<double, 2> u{300.0 * std::sin(0.01 * k), -200.0 * std::cos(0.013 * k)};
    ASSERT_TRUE(plant.step(u, k * 1e-3, (k + 1) * 1e-3));
    Vector uv(2);
    uv << u[0], u[1];
    x = exact.Ad * x + exact.Bd * uv;
    Vector y(4);
    for (int i = 0; i < 4; ++i) y(i) = plant.measurement()[i];
    max_rel = std::max(max_rel, (y - model().C1 * x).norm() / std::max(1e-12, (model().C1 * x).norm()));
  }
  EXPECT_LT(max_rel, 1e-6);
}

TEST(PlantCore, TruthIsConsistentWithTheModel) {
  RoadConfig rc;
  rc.type = "bump";
  rc.speed_m_s = 12.5;
  const RoadProfile road(rc, 2.0);
  PlantCore plant(model(), PlantConfig{}, road, {});
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(plant.step({100.0, 50.0}, k * 1e-3, (k + 1) * 1e-3));
  const PlantTruth& s = plant.truth();
  Eigen::Map<const Eigen::Matrix<double, 8, 1>> x(s.x.data());
  const Vector z = model().C2 * x + model().D2 * Eigen::Vector2d(100.0, 50.0);
  EXPECT_NEAR(s.zs_ddot, z(0), 1e-9);
  EXPECT_NEAR(s.phi_ddot, z(1), 1e-9);
  EXPECT_NEAR(s.defl_f, z(2), 1e-12);
  EXPECT_NEAR(s.tire_load_f, model().params.ktf * (x(4) - s.road_f), 1e-6);
  EXPECT_DOUBLE_EQ(s.force[0], 100.0);
  EXPECT_DOUBLE_EQ(s.fault_n[0], 0.0);
  EXPECT_GT(s.road_f, 0.0);
}

TEST(PlantCore, SaturationAndLag) {
  const RoadProfile road = flat_road();
  PlantConfig c;
  c.saturation = true;
  c.force_limit_n = 1000.0;
  c.actuator_lag = true;
  c.actuator_time_constant_s = 0.01;
  PlantCore plant(model(), c, road, {});
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(plant.step({5000.0, 500.0}, k * 1e-3, (k + 1) * 1e-3));
  // After 10 ms of a first-order lag with tau = 10 ms: 1 - e^-1 of the (saturated) command.
  ASSERT_TRUE(plant.step({5000.0, 500.0}, 0.010, 0.011));
  EXPECT_NEAR(plant.truth().force[0], 1000.0 * (1 - std::exp(-1.0)), 1.0);
  EXPECT_NEAR(plant.truth().force[1], 500.0 * (1 - std::exp(-1.0)), 0.5);
  for (int k = 11; k < 200; ++k) ASSERT_TRUE(plant.step({5000.0, 500.0}, k * 1e-3, (k + 1) * 1e-3));
  EXPECT_NEAR(plant.truth().force[0], 1000.0, 1e-3);
}

TEST(PlantCore, TyreLiftOffCannotPull) {
  // A 0.3 m drop under both wheels at 0.1 s: without lift-off the tyre "pulls" the wheel down
  // with more than the static load; with it, the dynamic tyre load is capped at the static load.
  const double drop = -0.3;
  const std::string csv = testing::TempDir() + "/drop.csv";
  {
    FILE* f = std::fopen(csv.c_str(), "w");
    std::fprintf(f, "t,zr_front,zr_rear\n0,0,0\n0.1,0,0\n0.101,%g,%g\n2,%g,%g\n", drop, drop, drop, drop);
    std::fclose(f);
  }
  RoadConfig drop_road;
  drop_road.type = "csv";
  drop_road.csv_path = csv;
  const RoadProfile road(drop_road, 1.0);
  PlantConfig with;
  with.tyre_liftoff = true;
  PlantCore lifting(model(), with, road, {});
  PlantCore linear(model(), PlantConfig{}, road, {});
  const VehicleParams& p = model().params;
  const double static_front = 9.81 * (p.ms * p.b / (p.a + p.b) + p.muf);
  double max_lifting = -1e9, max_linear = -1e9;
  bool lifted = false;
  for (int k = 0; k < 500; ++k) {
    ASSERT_TRUE(lifting.step({0, 0}, k * 1e-3, (k + 1) * 1e-3));
    ASSERT_TRUE(linear.step({0, 0}, k * 1e-3, (k + 1) * 1e-3));
    max_lifting = std::max(max_lifting, lifting.truth().tire_load_f);
    max_linear = std::max(max_linear, linear.truth().tire_load_f);
    lifted = lifted || lifting.truth().wheel_lifted_f;
  }
  EXPECT_TRUE(lifted);
  EXPECT_GT(max_linear, static_front);
  EXPECT_LE(max_lifting, static_front + 1e-9);
}

TEST(PlantCore, SeededSensorNoise) {
  const RoadProfile road = flat_road();
  PlantConfig c;
  c.sensor_noise = true;
  c.sensor_noise_std = {1e-2, 1e-2, 1e-3, 1e-3};
  c.sensor_noise_seed = 7;
  PlantCore a(model(), c, road, {}), b(model(), c, road, {});
  c.sensor_noise_seed = 8;
  PlantCore other(model(), c, road, {});
  double sum2 = 0;
  const int n = 2000;
  bool differs = false;
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(a.step({0, 0}, k * 1e-3, (k + 1) * 1e-3));
    ASSERT_TRUE(b.step({0, 0}, k * 1e-3, (k + 1) * 1e-3));
    ASSERT_TRUE(other.step({0, 0}, k * 1e-3, (k + 1) * 1e-3));
    EXPECT_EQ(a.measurement(), b.measurement());
    differs = differs || a.measurement()[0] != other.measurement()[0];
    sum2 += a.measurement()[0] * a.measurement()[0];
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(std::sqrt(sum2 / n), 1e-2, 1e-3);  // the plant is at rest: y is the noise
}

TEST(PlantCore, FaultsShapeTheAppliedForce) {
  const RoadProfile road = flat_road();
  std::vector<FaultEvent> faults = {
      {0.1, Actuator::Front, FaultKind::Offset, 200.0, "offset"},
      {0.2, Actuator::Rear, FaultKind::Loss, 0.5, "loss"},
      {0.3, Actuator::Front, FaultKind::Stuck, 0.0, "stuck"},
  };
  PlantCore plant(model(), PlantConfig{}, road, faults);
  auto at = [&](double t, std::array<double, 2> u) {
    const int k = static_cast<int>(std::lround(t * 1000));
    EXPECT_TRUE(plant.step(u, k * 1e-3, (k + 1) * 1e-3));
    return plant.truth();
  };
  for (int k = 0; k < 100; ++k) at(k * 1e-3, {10, 10});
  EXPECT_DOUBLE_EQ(at(0.1, {10, 10}).force[0], 210.0);
  EXPECT_DOUBLE_EQ(plant.truth().fault_n[0], 200.0);
  for (int k = 101; k < 200; ++k) at(k * 1e-3, {10, 10});
  EXPECT_DOUBLE_EQ(at(0.2, {10, 40}).force[1], 20.0);
  for (int k = 201; k < 300; ++k) at(k * 1e-3, {10, 40});
  at(0.3, {30, 40});
  EXPECT_DOUBLE_EQ(at(0.301, {-500, 40}).force[0], 230.0);  // stuck at the force it had
}

TEST(PlantCore, StepDoesNotAllocate) {
  AFTC_SKIP_UNLESS_MALLOC_COUNTED();
  RoadConfig rc;
  rc.type = "random";
  rc.speed_m_s = 20.0;
  const RoadProfile road(rc, 2.0);
  PlantCore plant(model(), PlantConfig{}, road, {{0.05, Actuator::Both, FaultKind::Ramp, 100.0, ""}});
  ASSERT_TRUE(plant.step({0, 0}, 0.0, 1e-3));
  test::AllocationCounter counter;
  for (int k = 1; k < 200; ++k) ASSERT_TRUE(plant.step({1.0 * k, -1.0 * k}, k * 1e-3, (k + 1) * 1e-3));
  EXPECT_EQ(counter.count(), 0);
}

TEST(PlantCore, RejectsBadCommandsAndConfig) {
  const RoadProfile road = flat_road();
  PlantCore plant(model(), PlantConfig{}, road, {});
  EXPECT_FALSE(plant.step({std::nan(""), 0.0}, 0.0, 1e-3));
  EXPECT_FALSE(plant.step({0.0, 0.0}, 1e-3, 1e-3));
  PlantConfig bad;
  bad.actuator_time_constant_s = -1;
  EXPECT_THROW(PlantCore(model(), bad, road, {}), InvalidSetting);
}
