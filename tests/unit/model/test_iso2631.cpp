// ISO 2631-1 Wk (aftc/model/iso2631.hpp): the continuous weighting against the standard.
#include <gtest/gtest.h>

#include <cmath>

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
