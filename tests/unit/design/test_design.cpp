// The whole design (design.hpp): re-verification of stored gains and the sampled loops.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "aftc/config/config_error.hpp"
#include "aftc/design/design.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::paper_design;

TEST(Verification, TamperedGainsAreRejected) {
  DesignResult d = paper_design();
  d.L *= 0.0;  // observer without correction: marginal fault modes
  EXPECT_THROW(verify_design(d), DesignError);
  DesignResult k = paper_design();
  k.K.Cc *= -5.0;
  EXPECT_THROW(verify_design(k), DesignError);
}

TEST(Verification, SampledLoopsStableAt1kHz) {
  const SampledFigures f = sampled_figures(paper_design(), 1000.0);
  EXPECT_LT(f.controller_loop_spectral_radius, 1.0);
  EXPECT_LT(f.observer_spectral_radius, 1.0);
  EXPECT_THROW(sampled_figures(paper_design(), 0.0), std::invalid_argument);
}

TEST(Design, PoleSummaryOfAKnownMatrix) {
  // Poles -1, -10 and -2 +- 3j.
  Matrix A = Matrix::Zero(4, 4);
  A(0, 0) = -1.0;
  A(1, 1) = -10.0;
  A(2, 2) = -2.0;
  A(2, 3) = 3.0;
  A(3, 2) = -3.0;
  A(3, 3) = -2.0;
  const PoleSummary p = summarize_poles(A);
  EXPECT_NEAR(p.max_real, -1.0, 1e-12);
  EXPECT_NEAR(p.min_real, -10.0, 1e-12);
  EXPECT_NEAR(p.max_modulus, 10.0, 1e-12);
  EXPECT_NEAR(p.min_modulus, 1.0, 1e-12);
}

TEST(Design, PaperDesignFiguresAgreeWithTheLoopsBuiltHere) {
  const DesignResult& d = paper_design();
  EXPECT_EQ(d.M, 50.0 * Matrix::Identity(2, 2));  // design.fault_gain_n = 50
  EXPECT_EQ(d.beta, 0.8);
  EXPECT_EQ(d.observer_method, ObserverMethod::Riccati);
  EXPECT_EQ(d.config.design.controller.method, ControllerMethod::PaperHinf);
  EXPECT_GT(d.sb10fd_calls, 10);  // a bisection, not a single call
  // Plant + Controller I (u = K y, positive feedback) and the observer error, assembled here.
  const HalfCarModel m = build_halfcar_model(d.config.vehicle);
  const Eigen::Index n = m.A.rows(), nk = d.K.Ac.rows();
  Matrix loop(n + nk, n + nk);
  loop << m.A + m.B * d.K.Dc * m.C1, m.B * d.K.Cc, d.K.Bc * m.C1, d.K.Ac;
  EXPECT_NEAR(d.controller_loop_poles.max_real, spectral_abscissa(loop), 1e-9);
  const AugmentedFaultModel aug = build_augmented_fault_model(m, d.M);
  const Matrix error_dynamics = aug.Aef - d.L * aug.Ce;
  EXPECT_NEAR(d.observer_poles.max_real, spectral_abscissa(error_dynamics), 1e-9);
  EXPECT_NEAR(d.observer_poles.max_modulus, eigenvalues(error_dynamics).cwiseAbs().maxCoeff(),
              1e-9 * d.observer_poles.max_modulus);
}

TEST(Design, SampledObserverRadiusIsTheExponentialOfItsPoles) {
  // ZOH: eig(expm(A T)) = exp(eig(A) T), so the sampled observer's spectral radius is
  // max exp(Re(lambda) T) of the continuous error dynamics.
  const DesignResult& d = paper_design();
  const AugmentedFaultModel aug = build_augmented_fault_model(build_halfcar_model(d.config.vehicle), d.M);
  const Eigen::VectorXcd poles = eigenvalues(aug.Aef - d.L * aug.Ce);
  for (double rate : {500.0, 1000.0, 4000.0}) {
    double expected = 0;
    for (Eigen::Index i = 0; i < poles.size(); ++i) expected = std::max(expected, std::exp(poles(i).real() / rate));
    const SampledFigures f = sampled_figures(d, rate);
    EXPECT_EQ(f.rate_hz, rate);
    EXPECT_NEAR(f.observer_spectral_radius, expected, 1e-9) << rate;
    EXPECT_LT(f.controller_loop_spectral_radius, 1.0) << rate;
  }
  EXPECT_THROW(sampled_figures(d, -1000.0), std::invalid_argument);
  EXPECT_THROW(sampled_figures(d, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(Design, VerifyRecomputesTheStoredFigures) {
  DesignResult d = paper_design();
  d.hinf_norm_verified = d.hinf_norm_sweep = d.passive_norm = 0;
  d.observer_norm_verified = d.observer_norm_sweep = d.beta = 0;
  d.closed_loop_stable = false;
  d.controller_loop_poles = PoleSummary{};
  verify_design(d);
  const DesignResult& ref = paper_design();
  EXPECT_TRUE(d.closed_loop_stable);
  EXPECT_NEAR(d.hinf_norm_verified, ref.hinf_norm_verified, 1e-9 * ref.hinf_norm_verified);
  EXPECT_NEAR(d.hinf_norm_sweep, ref.hinf_norm_sweep, 1e-9 * ref.hinf_norm_sweep);
  EXPECT_NEAR(d.passive_norm, ref.passive_norm, 1e-9 * ref.passive_norm);
  EXPECT_NEAR(d.observer_norm_verified, ref.observer_norm_verified, 1e-9 * ref.observer_norm_verified);
  EXPECT_EQ(d.beta, 0.8);
  EXPECT_NEAR(d.controller_loop_poles.max_real, ref.controller_loop_poles.max_real, 1e-9);
}

TEST(Design, VerifyHoldsTheGainsToTheirBounds) {
  // The same gains against a bound they do not meet: gamma below the loop's norm, or beta below
  // the observer's.
  DesignResult g = paper_design();
  g.gamma = 0.9 * g.hinf_norm_verified;
  EXPECT_THROW(verify_design(g), DesignError);
  DesignResult b = paper_design();
  b.config.design.observer.beta = 0.9 * b.observer_norm_verified;
  EXPECT_THROW(verify_design(b), DesignError);
  DesignResult ok = paper_design();
  EXPECT_NO_THROW(verify_design(ok));
}

TEST(Design, InvalidConfigurationIsRefusedBeforeAnySynthesis) {
  VehicleConfig c;
  c.vehicle.ktr = -160000.0;
  try {
    design(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "vehicle.ktr");
    EXPECT_EQ(e.file(), "<design config>");
  }
}
