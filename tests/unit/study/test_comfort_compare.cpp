// The design comparison (aftc-design --compare): simulated figures against the exact
// covariance, robustness to an actuator lag and a heavier body.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "aftc/sim/simulation.hpp"
#include "aftc/study/comfort_compare.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::comfort_design;
using aftc::test::paper_design;

namespace {

using test::class_c;

}  // namespace

TEST(ComfortDesign, CovarianceAgreesWithSimulation) {
  const DesignResult& d = comfort_design();
  for (bool delayed : {false, true}) {
    CompareCase c;
    c.name = delayed ? "C_72kmh_delayed" : "C_72kmh";
    c.road = class_c(72, delayed);
    c.road.seed = 3;
    c.duration_s = 120;
    for (const DesignResult* des : {static_cast<const DesignResult*>(nullptr), &d}) {
      const CompareRow r = evaluate_design(CompareDesign{des ? "iso_h2" : "passive", des}, c, d, 0.08);
      ASSERT_GT(r.exact_wk_rms, 0);
      EXPECT_NEAR(r.wk_rms / r.exact_wk_rms, 1.0, 0.04) << c.name << " " << r.design;
      EXPECT_NEAR(r.zs_ddot_rms / r.exact_zs_ddot_rms, 1.0, 0.04) << c.name << " " << r.design;
      for (int k = 0; k < 2; ++k) {
        EXPECT_NEAR(r.tyre_load_rel_rms[k] / r.exact_tyre_load_rel_rms[k], 1.0, 0.05) << c.name << " " << k;
        EXPECT_NEAR(r.defl_rms[k] / r.exact_defl_rms[k], 1.0, 0.08) << c.name << " " << k;
      }
    }
  }
}

TEST(ComfortDesign, RobustToActuatorLagAndHeavierBody) {
  const DesignResult& d = comfort_design();
  for (double kmh : {20.0, 72.0}) {
    const auto rows = robustness(CompareDesign{"iso_h2", &d}, d.config.vehicle, kmh / 3.6);
    ASSERT_EQ(rows.size(), 3u);
    for (const RobustnessRow& r : rows) {
      EXPECT_TRUE(r.stable) << r.condition;
      EXPECT_LT(r.spectral_abscissa, 0) << r.condition;
      EXPECT_LT(r.sampled_spectral_radius, 1.0) << r.condition;
      EXPECT_LT(r.wk_change, -0.08) << r.condition;  // the comfort gain survives (measured: >= 11%)
    }
    EXPECT_EQ(rows[1].condition, "actuator_lag_10ms");
    EXPECT_GT(rows[1].wk_change, rows[0].wk_change);  // the lag costs some of the gain
  }
}

TEST(ComfortCompare, StandardCasesAreTheComparisonsRoads) {
  const std::vector<CompareCase> cases = standard_compare_cases(30.0, 17);
  ASSERT_EQ(cases.size(), 5u);
  const char* names[] = {"C_20kmh", "C_20kmh_delayed", "C_72kmh", "C_72kmh_delayed", "paper_bump"};
  for (std::size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(cases[i].name, names[i]);
  for (std::size_t i = 0; i < 4; ++i) {
    const CompareCase& c = cases[i];
    EXPECT_EQ(c.road.type, "random") << c.name;
    EXPECT_EQ(c.road.iso_class, "C") << c.name;
    EXPECT_NEAR(c.road.speed_m_s, (i < 2 ? 20.0 : 72.0) / 3.6, 1e-12) << c.name;
    EXPECT_EQ(c.road.rear_delayed, i % 2 == 1) << c.name;
    EXPECT_EQ(c.road.seed, 17u) << c.name;
    EXPECT_EQ(c.duration_s, 30.0) << c.name;
  }
  EXPECT_EQ(cases[4].road.type, "bump");
  EXPECT_NEAR(cases[4].road.speed_m_s, 12.5, 1e-12);  // the paper's 45 km/h
  EXPECT_EQ(cases[4].duration_s, 10.0);
  EXPECT_NO_THROW(standard_compare_cases(10.0, 1));
  EXPECT_THROW(standard_compare_cases(9.99, 1), std::invalid_argument);
  EXPECT_THROW(standard_compare_cases(std::nan(""), 1), std::invalid_argument);
  EXPECT_THROW(standard_compare_cases(std::numeric_limits<double>::infinity(), 1), std::invalid_argument);
}

TEST(ComfortCompare, PassiveRowOnTheBumpIsTheSimulatedPassiveCar) {
  const DesignResult& carrier = paper_design();
  CompareCase bump = standard_compare_cases(10.0, 1).back();
  bump.duration_s = 3.0;
  const CompareRow row = evaluate_design(CompareDesign{"passive", nullptr}, bump, carrier, 0.08);
  EXPECT_EQ(row.design, "passive");
  EXPECT_EQ(row.road_case, "paper_bump");
  EXPECT_FALSE(row.interrupted);
  // The same run by hand: passive, no fault, no compensation.
  Scenario s;
  s.duration_s = 3.0;
  s.road = bump.road;
  s.road.wheelbase_m = carrier.config.vehicle.a + carrier.config.vehicle.b;
  const CaseResult r = run_case(s, carrier, SimCase{"passive", ControllerType::Passive, false, CompensationMode::Off});
  const auto loads = static_wheel_loads(carrier.config.vehicle);
  EXPECT_DOUBLE_EQ(row.wk_rms, r.metrics.comfort.wk_rms);
  EXPECT_DOUBLE_EQ(row.zs_ddot_rms, r.metrics.rms.at("zs_ddot"));
  EXPECT_DOUBLE_EQ(row.defl_peak[1], r.metrics.peak.at("defl_r"));
  EXPECT_DOUBLE_EQ(row.tyre_load_rel_rms[0], r.metrics.rms.at("tire_load_f") / loads[0]);
  EXPECT_DOUBLE_EQ(row.defl_peak_vs_rattle, std::max(row.defl_peak[0], row.defl_peak[1]) / 0.08);
  EXPECT_EQ(row.force_rms[0], 0.0);
  EXPECT_EQ(row.force_rms[1], 0.0);
  // No exact figures for a bump (not a stationary random road).
  EXPECT_EQ(row.exact_wk_rms, -1.0);
  EXPECT_EQ(row.exact_defl_rms[0], -1.0);
  // Asked to stop: an interrupted row without figures.
  const std::atomic<bool> stop{true};
  const CompareRow stopped = evaluate_design(CompareDesign{"paper", &carrier}, bump, carrier, 0.08, &stop);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_EQ(stopped.design, "paper");
  EXPECT_EQ(stopped.wk_rms, 0.0);
}

TEST(ComfortCompare, PassiveCarIsItsOwnReferenceUnderEveryCondition) {
  const std::vector<RobustnessRow> rows = robustness(CompareDesign{"passive", nullptr}, VehicleParams{}, 20.0);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].condition, "nominal");
  EXPECT_EQ(rows[1].condition, "actuator_lag_10ms");
  EXPECT_EQ(rows[2].condition, "body_mass_plus_20pct");
  for (const RobustnessRow& r : rows) {
    EXPECT_EQ(r.design, "passive");
    EXPECT_TRUE(r.stable) << r.condition;
    EXPECT_NEAR(r.wk_change, 0.0, 1e-9) << r.condition;
    EXPECT_NEAR(r.tyre_change, 0.0, 1e-9) << r.condition;
    EXPECT_NEAR(r.defl_change, 0.0, 1e-9) << r.condition;
    EXPECT_LT(r.spectral_abscissa, 0.0) << r.condition;
    EXPECT_LT(r.sampled_spectral_radius, 1.0) << r.condition;
    EXPECT_GT(r.wk_rms, 0.0) << r.condition;
  }
  // The lag changes nothing without a controller; the heavier body is another car.
  EXPECT_NEAR(rows[1].passive_wk_rms, rows[0].passive_wk_rms, 1e-9 * rows[0].passive_wk_rms);
  EXPECT_GT(std::abs(rows[2].passive_wk_rms / rows[0].passive_wk_rms - 1), 0.01);
}

TEST(ComfortCompare, BodyAccelerationResponseIsThePlantsTransferFunction) {
  // Passive: |zs''/zr| with the same road height on both wheels, from the model's matrices.
  const VehicleParams p;
  const HalfCarModel m = build_halfcar_model(p);
  StateSpace road_to_zs_ddot{m.A, m.Bd * Vector::Ones(2), m.A.row(1), Matrix::Zero(1, 1)};
  const std::vector<double> f{0.5, 1.2, 4.0, 10.6, 25.0};
  const std::vector<CompareDesign> designs{{"passive", nullptr}, {"paper", &paper_design()}};
  const auto g = body_acceleration_response(designs, p, f);
  ASSERT_EQ(g.size(), 2u);
  ASSERT_EQ(g[0].size(), f.size());
  ASSERT_EQ(g[1].size(), f.size());
  constexpr double kTwoPi = 2 * 3.14159265358979323846;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double expected = std::abs(road_to_zs_ddot.frequency_response(kTwoPi * f[i])(0, 0));
    EXPECT_NEAR(g[0][i], expected, 1e-9 * expected) << f[i];
    EXPECT_DOUBLE_EQ(g[1][i], body_acceleration_gain(m, &paper_design().K, f[i])) << f[i];
  }
  EXPECT_TRUE(body_acceleration_response({}, p, f).empty());
}
