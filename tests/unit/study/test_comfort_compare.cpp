// The design comparison (aftc-design --compare): simulated figures against the exact
// covariance, robustness to an actuator lag and a heavier body.
#include <gtest/gtest.h>

#include "aftc/study/comfort_compare.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::comfort_design;

namespace {

RoadConfig class_c(double kmh, bool delayed) {
  RoadConfig r;
  r.type = "random";
  r.iso_class = "C";
  r.speed_m_s = kmh / 3.6;
  r.rear_delayed = delayed;
  return r;
}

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
