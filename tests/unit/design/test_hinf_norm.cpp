// H-infinity norms (aftc/design/hinf_norm.hpp) of systems whose norm is known in closed form,
// by SLICOT AB13DD and by the frequency sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "aftc/design/hinf_norm.hpp"

using namespace aftc;

namespace {

StateSpace first_order(double a, double b) {  // b / (s + a)
  return StateSpace{Matrix::Constant(1, 1, -a), Matrix::Constant(1, 1, b), Matrix::Constant(1, 1, 1.0),
                    Matrix::Zero(1, 1)};
}

StateSpace second_order(double w0, double z) {  // w0^2 / (s^2 + 2 z w0 s + w0^2)
  StateSpace s;
  s.A = Matrix(2, 2);
  s.A << 0.0, 1.0, -w0 * w0, -2 * z * w0;
  s.B = Matrix(2, 1);
  s.B << 0.0, 1.0;
  s.C = Matrix(1, 2);
  s.C << w0 * w0, 0.0;
  s.D = Matrix::Zero(1, 1);
  return s;
}

}  // namespace

TEST(HinfNorm, FirstOrderLagHasItsDcGain) {
  // ||1/(s+1)|| = 1 at w = 0; ||5/(s+2)|| = 2.5.
  const HinfNorm a = hinf_norm_ab13dd(first_order(1.0, 1.0));
  EXPECT_NEAR(a.norm, 1.0, 1e-9);
  EXPECT_NEAR(a.peak_frequency_rad_s, 0.0, 1e-6);
  EXPECT_NEAR(hinf_norm_ab13dd(first_order(2.0, 5.0)).norm, 2.5, 1e-9);
  // The sweep cannot reach w = 0: from 1e-4 rad/s it sees 1/sqrt(1 + 1e-8).
  const HinfNorm s = hinf_norm_sweep(first_order(1.0, 1.0), 1e-4, 1e4);
  EXPECT_NEAR(s.norm, 1.0, 1e-8);
  EXPECT_LE(s.norm, 1.0);
  EXPECT_NEAR(s.peak_frequency_rad_s, 1e-4, 1e-9);
}

TEST(HinfNorm, LightlyDampedResonancePeak) {
  // Peak 1 / (2 z sqrt(1 - z^2)) at w0 sqrt(1 - 2 z^2).
  for (double z : {0.02, 0.05, 0.3}) {
    const double w0 = 10.0;
    const double peak = 1.0 / (2 * z * std::sqrt(1 - z * z)), w_peak = w0 * std::sqrt(1 - 2 * z * z);
    const HinfNorm a = hinf_norm_ab13dd(second_order(w0, z));
    EXPECT_NEAR(a.norm, peak, 1e-8 * peak) << z;
    EXPECT_NEAR(a.peak_frequency_rad_s, w_peak, 1e-4 * w_peak) << z;
    const HinfNorm s = hinf_norm_sweep(second_order(w0, z), 1e-2, 1e4);
    EXPECT_NEAR(s.norm, peak, 1e-8 * peak) << z;
    EXPECT_NEAR(s.peak_frequency_rad_s, w_peak, 1e-4 * w_peak) << z;
  }
}

TEST(HinfNorm, MimoNormIsTheLargestSingularValue) {
  // diag(1/(s+1), 3/(s+2)): max(1, 1.5) at DC.
  StateSpace d;
  d.A = Matrix::Zero(2, 2);
  d.A.diagonal() << -1.0, -2.0;
  d.B = Matrix::Identity(2, 2);
  d.C = Matrix::Zero(2, 2);
  d.C.diagonal() << 1.0, 3.0;
  d.D = Matrix::Zero(2, 2);
  EXPECT_NEAR(hinf_norm_ab13dd(d).norm, 1.5, 1e-9);
  EXPECT_NEAR(hinf_norm_sweep(d, 1e-5, 1e3).norm, 1.5, 1e-8);
  // One state driven by two inputs, [1, 1]/(s + 1): sigma_max = sqrt 2 / |jw + 1|.
  const StateSpace row{Matrix::Constant(1, 1, -1.0), Matrix::Ones(1, 2), Matrix::Ones(1, 1), Matrix::Zero(1, 2)};
  EXPECT_NEAR(hinf_norm_ab13dd(row).norm, std::sqrt(2.0), 1e-9);
}

TEST(HinfNorm, FeedthroughSetsTheHighFrequencyLimit) {
  // (s + 0.1) / (s + 1) = 1 - 0.9 / (s + 1): 0.1 at DC, rising to 1 at infinite frequency.
  const StateSpace g{Matrix::Constant(1, 1, -1.0), Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, -0.9),
                     Matrix::Constant(1, 1, 1.0)};
  EXPECT_NEAR(hinf_norm_ab13dd(g).norm, 1.0, 1e-9);
  const HinfNorm s = hinf_norm_sweep(g, 1e-3, 1e3);
  EXPECT_DOUBLE_EQ(s.norm, 1.0);
  EXPECT_EQ(s.peak_frequency_rad_s, std::numeric_limits<double>::infinity());
}

TEST(HinfNorm, DegenerateAndInconsistentSystems) {
  // No inputs or no outputs: the zero system.
  const StateSpace no_input{Matrix::Constant(1, 1, -1.0), Matrix::Zero(1, 0), Matrix::Ones(1, 1), Matrix::Zero(1, 0)};
  EXPECT_EQ(hinf_norm_ab13dd(no_input).norm, 0.0);
  StateSpace bad = first_order(1.0, 1.0);
  bad.B = Matrix::Zero(2, 1);
  EXPECT_THROW(hinf_norm_ab13dd(bad), std::invalid_argument);
  EXPECT_THROW(hinf_norm_sweep(bad, 1e-3, 1e3), std::invalid_argument);
}
