// ISO 2631-1 Wk (aftc/model/iso2631.hpp): the continuous weighting against the standard.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>

#include "aftc/model/iso2631.hpp"

using namespace aftc;

// ISO 2631-1:1997 Table 3, Wk (factor / 1000 in the standard) at the one-third-octave band
// centres n = -3 .. 19 (exact centres 10^(n/10) Hz: 0.5 .. 80 Hz). The same numbers appear in
// several public transcriptions and, at 6.3 Hz, in ISO 8041-1:2017 Table B.8 (1.054).
TEST(IsoWk, ContinuousResponseMatchesTheStandardsTable) {
  const double table[] = {0.418, 0.459, 0.477, 0.482, 0.484, 0.494, 0.531, 0.631, 0.804, 0.967, 1.039, 1.054,
                          1.036, 0.988, 0.902, 0.768, 0.636, 0.513, 0.405, 0.314, 0.246, 0.186, 0.132};
  for (int n = -3; n <= 19; ++n) {
    const double f = std::pow(10.0, n / 10.0);
    const double expected = table[n + 3];
    EXPECT_NEAR(std::abs(iso2631_wk_response(f)), expected, 0.02 * expected) << "f = " << f << " Hz";
  }
  // band limits: far below 0.4 Hz and far above 100 Hz the weighting vanishes
  EXPECT_LT(std::abs(iso2631_wk_response(0.02)), 0.002);
  EXPECT_LT(std::abs(iso2631_wk_response(1000.0)), 0.002);
}

namespace {
constexpr double kPi = 3.14159265358979323846;

/// Wk transcribed directly from ISO 2631-1:1997 Annex A (Table A.2 for Wk), in the standard's
/// own factored form, independently of the section coefficients of iso2631.hpp:
///   Hh = 1 / (1 + sqrt2 w1/s + (w1/s)^2),   Hl = 1 / (1 + sqrt2 s/w2 + (s/w2)^2),
///   Ht = (1 + s/w3) / (1 + s/(Q4 w4) + (s/w4)^2),
///   Hs = (1 + s/(Q5 w5) + (s/w5)^2) / (1 + s/(Q6 w6) + (s/w6)^2) * (w5/w6)^2,
/// f1 = 0.4, f2 = 100, f3 = f4 = 12.5, Q4 = 0.63, f5 = 2.37, Q5 = 0.91, f6 = 3.35, Q6 = 0.91 Hz.
std::complex<double> annex_a_wk(double f_hz) {
  const std::complex<double> s(0.0, 2 * kPi * f_hz);
  const double w1 = 2 * kPi * 0.4, w2 = 2 * kPi * 100.0, w3 = 2 * kPi * 12.5, w4 = 2 * kPi * 12.5,
               w5 = 2 * kPi * 2.37, w6 = 2 * kPi * 3.35;
  const double q4 = 0.63, q5 = 0.91, q6 = 0.91, r2 = std::sqrt(2.0);
  const std::complex<double> hh = 1.0 / (1.0 + r2 * w1 / s + (w1 / s) * (w1 / s));
  const std::complex<double> hl = 1.0 / (1.0 + r2 * s / w2 + (s / w2) * (s / w2));
  const std::complex<double> ht = (1.0 + s / w3) / (1.0 + s / (q4 * w4) + (s / w4) * (s / w4));
  const std::complex<double> hs =
      (1.0 + s / (q5 * w5) + (s / w5) * (s / w5)) / (1.0 + s / (q6 * w6) + (s / w6) * (s / w6)) * (w5 / w6) * (w5 / w6);
  return hh * hl * ht * hs;
}

std::complex<double> product_of_sections(const std::array<Iso2631Section, 4>& sections, std::complex<double> s) {
  std::complex<double> h = 1.0;
  for (const Iso2631Section& q : sections) h *= (q.b2 * s * s + q.b1 * s + q.b0) / (q.a2 * s * s + q.a1 * s + q.a0);
  return h;
}
}  // namespace

TEST(IsoWk, ResponseEqualsTheStandardsFactoredForm) {
  for (double f = 0.05; f < 400.0; f *= 1.07) {
    const std::complex<double> expected = annex_a_wk(f);
    EXPECT_NEAR(std::abs(iso2631_wk_response(f) - expected), 0.0, 1e-12 * std::abs(expected)) << "f = " << f << " Hz";
  }
  // The shape the standard's table describes: about 0.5 at 1 Hz, a plateau near 1.05 between 5
  // and 8 Hz, and the peak of the whole band there.
  EXPECT_NEAR(std::abs(iso2631_wk_response(1.0)), 0.482, 0.005);
  double peak = 0, peak_f = 0;
  for (double f = 0.1; f < 100.0; f *= 1.001) {
    const double g = std::abs(iso2631_wk_response(f));
    if (g > peak) peak = g, peak_f = f;
  }
  EXPECT_GT(peak, 1.04);
  EXPECT_LT(peak, 1.07);
  EXPECT_GT(peak_f, 5.0);
  EXPECT_LT(peak_f, 8.0);
}

TEST(IsoWk, SectionsInTheirDocumentedOrder) {
  const auto sec = iso2631_wk_sections();
  const double w1 = 2 * kPi * 0.4, w2 = 2 * kPi * 100.0;
  // high pass s^2 / (s^2 + sqrt2 w1 s + w1^2)
  EXPECT_EQ(sec[0].b2, 1.0);
  EXPECT_EQ(sec[0].b1, 0.0);
  EXPECT_EQ(sec[0].b0, 0.0);
  EXPECT_NEAR(sec[0].a1, std::sqrt(2.0) * w1, 1e-12);
  EXPECT_NEAR(sec[0].a0, w1 * w1, 1e-12);
  // low pass w2^2 / (s^2 + sqrt2 w2 s + w2^2): unit gain at DC
  EXPECT_EQ(sec[1].b2, 0.0);
  EXPECT_NEAR(sec[1].b0 / sec[1].a0, 1.0, 1e-15);
  EXPECT_NEAR(sec[1].a1, std::sqrt(2.0) * w2, 1e-9);
  // the a-v transition: unit gain at DC; the upward step: (f5/f6)^2 at DC, 1 at high frequency
  EXPECT_NEAR(sec[2].b0 / sec[2].a0, 1.0, 1e-15);
  EXPECT_NEAR(sec[3].b0 / sec[3].a0, std::pow(2.37 / 3.35, 2), 1e-15);
  EXPECT_EQ(sec[3].b2, 1.0);
  for (const Iso2631Section& q : sec) EXPECT_EQ(q.a2, 1.0);
  // Their product at s = j 2 pi f is the response.
  for (double f : {0.3, 1.0, 6.3, 50.0}) {
    const std::complex<double> s(0.0, 2 * kPi * f);
    EXPECT_NEAR(std::abs(product_of_sections(sec, s) - iso2631_wk_response(f)), 0.0, 1e-13) << f;
  }
}

TEST(IsoWk, WarpedSectionsMoveEveryCornerFrequency) {
  // The identity warp gives the sections themselves.
  const auto plain = iso2631_wk_sections();
  const auto same = iso2631_wk_sections_warped([](double w) { return w; });
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(same[k].b2, plain[k].b2);
    EXPECT_EQ(same[k].b1, plain[k].b1);
    EXPECT_EQ(same[k].b0, plain[k].b0);
    EXPECT_EQ(same[k].a1, plain[k].a1);
    EXPECT_EQ(same[k].a0, plain[k].a0);
  }
  // Scaling every corner by c scales the frequency axis: Wk_c(j c w) = Wk(j w).
  const double c = 2.5;
  const auto scaled = iso2631_wk_sections_warped([c](double w) { return c * w; });
  for (double f : {0.2, 1.0, 4.0, 12.5, 80.0}) {
    const std::complex<double> s(0.0, 2 * kPi * c * f);
    const std::complex<double> expected = iso2631_wk_response(f);
    EXPECT_NEAR(std::abs(product_of_sections(scaled, s) - expected), 0.0, 1e-12 * std::abs(expected)) << f;
  }
  EXPECT_EQ(kIso2631BandLimitHighHz, 100.0);
}
