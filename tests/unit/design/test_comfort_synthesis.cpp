// The ISO comfort design (beyond the paper): Wk as a state-space weight, the deflection-coordinate
// model, the H2 synthesis and its verification, the variance bounds and the exact covariance.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>

#include "aftc/design/comfort_synthesis.hpp"
#include "aftc/config/config_error.hpp"
#include "aftc/model/iso2631.hpp"
#include "aftc/runtime/road.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::comfort_design;

namespace {

constexpr double kPi = 3.14159265358979323846;

using test::class_c;

}  // namespace

TEST(ComfortDesign, WkStateSpaceIsTheStandardsWeighting) {
  const StateSpace full = iso2631_wk_state_space(), design_weight = wk_design_weight();
  EXPECT_EQ(full.states(), 8);
  EXPECT_EQ(design_weight.states(), 2);
  EXPECT_EQ(design_weight.D(0, 0), 0.0);  // strictly proper: D11 = 0 in the design plant
  for (double f : {0.1, 0.5, 1.0, 2.0, 5.0, 8.0, 12.5, 20.0, 80.0}) {
    const std::complex<double> g = full.frequency_response(2 * kPi * f)(0, 0);
    EXPECT_NEAR(std::abs(g - iso2631_wk_response(f)), 0.0, 1e-9 * std::abs(g)) << f;
    if (f >= 0.5 && f <= 30.0) {  // the design weight follows Wk within 16% where it matters
      const double w = std::abs(design_weight.frequency_response(2 * kPi * f)(0, 0));
      EXPECT_NEAR(std::log(w / std::abs(g)), 0.0, 0.16) << f;
    }
  }
  // ISO 2631-1 Table 3: Wk = 0.482 at 1 Hz (the full table is in test_metrics.cpp).
  EXPECT_NEAR(std::abs(full.frequency_response(2 * kPi * 1.0)(0, 0)), 0.482, 0.005);
}

TEST(ComfortDesign, LyapunovAndPadeAgainstClosedForms) {
  // x' = -a x + b w: P = b^2 / (2 a).
  const Matrix P = lyapunov_covariance(Matrix::Constant(1, 1, -3.0), Matrix::Constant(1, 1, 4.0));
  EXPECT_NEAR(P(0, 0), 4.0 / 6.0, 1e-12);
  EXPECT_THROW(lyapunov_covariance(Matrix::Constant(1, 1, 0.5), Matrix::Constant(1, 1, 1.0)), DesignError);
  const double tau = 0.135;
  const StateSpace d = pade_delay(tau, 24);
  for (double w : {0.5, 5.0, 50.0}) {  // w tau up to 6.75 rad, well below 2 * 24
    const std::complex<double> g = d.frequency_response(w)(0, 0);
    EXPECT_NEAR(std::abs(g), 1.0, 1e-12);
    // Phase error of n sections 2 n atan(w tau / 2n) - w tau ~ (w tau)^3 / (12 n^2).
    const double wt = w * tau;
    EXPECT_NEAR(std::abs(g - std::polar(1.0, -wt)), 0.0, 1.1 * wt * wt * wt / (12 * 24 * 24) + 1e-12) << w;
  }
  EXPECT_THROW(pade_delay(0.0, 4), std::invalid_argument);
}

TEST(ComfortDesign, DeflectionCoordinatesKeepTheInputOutputMap) {
  const HalfCarModel m = build_halfcar_model(VehicleParams{});
  const RelativeModel r = build_relative_model(m);
  const StateSpace u_to_y{m.A, m.B, m.C1, Matrix::Zero(4, 2)}, u_to_y_rel{r.A, r.B, r.C1, Matrix::Zero(4, 2)};
  // Road: heights d into (A, Bd) against velocities s d into (Ar, G).
  const StateSpace d_to_z{m.A, m.Bd, m.C2, Matrix::Zero(6, 2)}, v_to_z{r.A, r.G, r.C2, Matrix::Zero(6, 2)};
  for (double w : {0.3, 7.0, 66.7, 400.0}) {
    const Eigen::MatrixXcd a = u_to_y.frequency_response(w), b = u_to_y_rel.frequency_response(w);
    EXPECT_LT((a - b).norm(), 1e-9 * a.norm()) << w;
    const Eigen::MatrixXcd c = d_to_z.frequency_response(w);
    const Eigen::MatrixXcd e = v_to_z.frequency_response(w) * std::complex<double>(0, w);
    EXPECT_LT((c - e).norm(), 1e-9 * c.norm()) << w;
  }
  const auto loads = static_wheel_loads(VehicleParams{});
  EXPECT_NEAR(loads[0] + loads[1], 9.81 * (600 + 72), 1e-9);
}

TEST(ComfortDesign, H2ControllerIsStableVerifiedAndOptimal) {
  const DesignResult& d = comfort_design();
  EXPECT_EQ(d.K.Ac.rows(), 12);  // the run-time cores and gains files fix 12 states
  EXPECT_EQ(d.K.Dc.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(d.closed_loop_stable);
  EXPECT_LT(d.controller_loop_poles.max_real, 0.0);
  EXPECT_NEAR(d.h2_cost, d.h2_cost_optimal, 1e-9 * d.h2_cost);
  EXPECT_LT(d.h2_cost_road, d.passive_h2_cost);
  EXPECT_LT(sampled_figures(d, 1000.0).controller_loop_spectral_radius, 1.0);

  // Local optimality, independent of SB10HD's formulas: no seeded perturbation lowers the cost.
  const HalfCarModel m = build_halfcar_model(d.config.vehicle);
  const GeneralizedPlant gp = build_iso_generalized_plant(m, d.config.design.controller.iso);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n01;
  int evaluated = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Controller K = d.K;
    for (Matrix* M : {&K.Ac, &K.Bc, &K.Cc}) {
      for (Eigen::Index i = 0; i < M->size(); ++i) M->data()[i] *= 1.0 + 1e-3 * n01(rng);
    }
    const StateSpace cl = close_loop(gp, K);
    if (!(spectral_abscissa(cl.A) < 0)) continue;
    ++evaluated;
    EXPECT_GE(h2_norm(cl), d.h2_cost * (1 - 1e-9)) << trial;
  }
  EXPECT_GE(evaluated, 10);
}

TEST(ComfortDesign, KeepsTheStaticStiffness) {
  // A slow actuator force (payload, an offset fault) must not deflect the suspension more than
  // on the passive car: the DC gain from actuator force to deflection is at most passive's.
  const DesignResult& d = comfort_design();
  const HalfCarModel m = build_halfcar_model(d.config.vehicle);
  const Eigen::Index n = m.A.rows(), nk = d.K.Ac.rows();
  StateSpace loop;
  loop.A = Matrix(n + nk, n + nk);
  loop.A << m.A + m.B * d.K.Dc * m.C1, m.B * d.K.Cc, d.K.Bc * m.C1, d.K.Ac;
  loop.B = Matrix::Zero(n + nk, 2);
  loop.B.topRows(n) = m.B;
  loop.C = Matrix::Zero(2, n + nk);
  loop.C.leftCols(n) = m.C1.bottomRows(2);
  loop.D = Matrix::Zero(2, 2);
  const StateSpace passive{m.A, m.B, m.C1.bottomRows(2), Matrix::Zero(2, 2)};
  const Eigen::MatrixXcd active_dc = loop.frequency_response(1e-6), passive_dc = passive.frequency_response(1e-6);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LE(std::abs(active_dc(k, k)), 1.05 * std::abs(passive_dc(k, k))) << k;
  }
}

TEST(ComfortDesign, VarianceBoundsHoldAndTheCheckCanFail) {
  const DesignResult& d = comfort_design();
  const HalfCarModel m = build_halfcar_model(d.config.vehicle);
  const IsoDesignConfig& iso = d.config.design.controller.iso;
  EXPECT_TRUE(iso_variance_bounds_met(m, d.K, iso));
  IsoDesignConfig stricter = iso;
  stricter.max_tyre_load_vs_passive = 1.0;  // equal road holding: this design trades 8% for comfort
  EXPECT_FALSE(iso_variance_bounds_met(m, d.K, stricter));
  // The final references differ from the starting ones (the bounds were active).
  EXPECT_NE(iso.tyre_load_ref_n[0], IsoDesignConfig{}.tyre_load_ref_n[0]);
}

TEST(ComfortDesign, ComfortBeatsPassiveOnTheExactCovariance) {
  const DesignResult& d = comfort_design();
  const HalfCarModel m = build_halfcar_model(d.config.vehicle);
  for (double kmh : {20.0, 72.0}) {
    for (bool delayed : {false, true}) {
      const StationaryFigures p = stationary_figures(m, nullptr, random_road_spectrum(class_c(kmh, delayed)));
      const StationaryFigures a = stationary_figures(m, &d.K, random_road_spectrum(class_c(kmh, delayed)));
      ASSERT_TRUE(a.stable);
      EXPECT_LT(a.wk_rms, 0.9 * p.wk_rms) << kmh << " " << delayed;
      for (int k = 0; k < 2; ++k) {
        EXPECT_LE(a.defl_rms[k], p.defl_rms[k] * 1.001) << kmh << " " << delayed << " wheel " << k;
        EXPECT_LE(a.tyre_load_rms[k], 1.1 * p.tyre_load_rms[k]) << kmh << " " << delayed << " wheel " << k;
      }
    }
  }
  // The paper's Controller I is barely better than passive and deflects much more.
  const DesignResult paper = design(VehicleConfig{});
  const StationaryFigures p = stationary_figures(m, nullptr, random_road_spectrum(class_c(72, false)));
  const StationaryFigures q = stationary_figures(m, &paper.K, random_road_spectrum(class_c(72, false)));
  EXPECT_GT(q.wk_rms, 0.98 * p.wk_rms);
  EXPECT_GT(q.defl_rms[0], 1.2 * p.defl_rms[0]);
}

TEST(ComfortSynthesis, SectionsAndSeriesAgainstTheirTransferFunctions) {
  using cd = std::complex<double>;
  // (2 s^2 + 3 s + 4) / (5 s^2 + 6 s + 7) and (s + 1) / (s^2 + 0.4 s + 9).
  const StateSpace a = second_order_section(2, 3, 4, 5, 6, 7), b = second_order_section(0, 1, 1, 1, 0.4, 9);
  const StateSpace ab = series(a, b);
  EXPECT_EQ(ab.states(), 4);
  for (double w : {0.0, 0.7, 3.0, 40.0}) {
    const cd s(0.0, w);
    const cd ga = (2.0 * s * s + 3.0 * s + 4.0) / (5.0 * s * s + 6.0 * s + 7.0);
    const cd gb = (s + 1.0) / (s * s + 0.4 * s + 9.0);
    EXPECT_NEAR(std::abs(a.frequency_response(w)(0, 0) - ga), 0.0, 1e-13) << w;
    EXPECT_NEAR(std::abs(b.frequency_response(w)(0, 0) - gb), 0.0, 1e-13) << w;
    EXPECT_NEAR(std::abs(ab.frequency_response(w)(0, 0) - ga * gb), 0.0, 1e-12) << w;
  }
  EXPECT_THROW(second_order_section(1, 1, 1, 0, 1, 1), std::invalid_argument);
  // A 1-input, 2-output system cannot feed a SISO one.
  const StateSpace wide{Matrix::Constant(1, 1, -1.0), Matrix::Ones(1, 1), Matrix::Ones(2, 1), Matrix::Zero(2, 1)};
  EXPECT_THROW(series(wide, a), std::invalid_argument);
}

TEST(ComfortSynthesis, H2NormsInClosedForm) {
  // ||b/(s + a)||_2 = b / sqrt(2 a);  ||w0^2/(s^2 + 2 z w0 s + w0^2)||_2^2 = w0 / (4 z).
  const StateSpace lag{Matrix::Constant(1, 1, -3.0), Matrix::Constant(1, 1, 2.0), Matrix::Ones(1, 1), Matrix::Zero(1, 1)};
  EXPECT_NEAR(h2_norm(lag), 2.0 / std::sqrt(6.0), 1e-12);
  const double w0 = 12.0, z = 0.2;
  StateSpace res = second_order_section(0, 0, w0 * w0, 1, 2 * z * w0, w0 * w0);
  EXPECT_NEAR(h2_norm(res), std::sqrt(w0 / (4 * z)), 1e-10);
  // Two independent outputs add in squares.
  const StateSpace two{Matrix::Constant(1, 1, -3.0), Matrix::Constant(1, 1, 2.0), Matrix::Constant(2, 1, 1.0),
                       Matrix::Zero(2, 1)};
  EXPECT_NEAR(h2_norm(two), std::sqrt(2.0) * 2.0 / std::sqrt(6.0), 1e-12);
  // Feedthrough: infinite; an unstable system: none.
  StateSpace direct = lag;
  direct.D(0, 0) = 0.1;
  EXPECT_THROW(h2_norm(direct), DesignError);
  StateSpace unstable = lag;
  unstable.A(0, 0) = 1.0;
  EXPECT_THROW(h2_norm(unstable), DesignError);
}

TEST(ComfortSynthesis, RoadIntensityAndStaticLoads) {
  // ISO 8608: one-sided displacement PSD Gd(n) = Gq (n0/n)^2, n = f/v, so the temporal PSD of
  // zr is Gq n0^2 v / f^2 and that of zr' is 4 pi^2 Gq n0^2 v (white); a two-sided intensity q
  // has one-sided PSD 2 q.
  const double gq = 256e-6, v = 20.0, n0 = 0.1, pi = 3.14159265358979323846;
  EXPECT_NEAR(iso8608_velocity_intensity(gq, v), 4 * pi * pi * gq * n0 * n0 * v / 2, 1e-18);
  EXPECT_NEAR(iso8608_velocity_intensity(4 * gq, 2 * v), 8 * iso8608_velocity_intensity(gq, v), 1e-15);
  // Wheel loads from the moment balance about the other axle, each wheel adding its own weight.
  VehicleParams p;
  const auto loads = static_wheel_loads(p, 10.0);
  EXPECT_NEAR(loads[0], 10.0 * (600.0 * 1.5 / 2.7 + 36.0), 1e-9);
  EXPECT_NEAR(loads[1], 10.0 * (600.0 * 1.2 / 2.7 + 36.0), 1e-9);
  p.a = 2.0;  // CG moved back: the rear carries more
  const auto moved = static_wheel_loads(p);
  EXPECT_GT(moved[1], moved[0]);
  EXPECT_NEAR(moved[0] + moved[1], 9.81 * (p.ms + p.muf + p.mur), 1e-9);
}
