// Implementation of aftc/model/iso2631.hpp's template (included from there only).
#pragma once

#include <cmath>

namespace aftc {

namespace iso2631_detail {
constexpr double kPi = 3.14159265358979323846;
// ISO 2631-1:1997 Annex A (Table A.2), weighting Wk, frequencies [Hz].
constexpr double kF1 = 0.4;    // high-pass band limit, Q1 = 1/sqrt 2
constexpr double kF2 = kIso2631BandLimitHighHz; // low-pass band limit, Q2 = 1/sqrt 2
constexpr double kF3 = 12.5;   // acceleration-velocity transition zero
constexpr double kF4 = 12.5;   // acceleration-velocity transition pole pair
constexpr double kQ4 = 0.63;
constexpr double kF5 = 2.37;   // upward step zero pair
constexpr double kQ5 = 0.91;
constexpr double kF6 = 3.35;   // upward step pole pair
constexpr double kQ6 = 0.91;

}  // namespace iso2631_detail

/// The four Wk sections with angular frequencies w(f) [rad/s]; `warp` maps 2 pi f to the
/// frequency used (identity for the continuous response, prewarping for the digital filter).
///   Hh = s^2 / (s^2 + sqrt2 w1 s + w1^2)                       band-limiting high pass
///   Hl = w2^2 / (s^2 + sqrt2 w2 s + w2^2)                      band-limiting low pass
///   Ht = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)               a-v transition
///   Hs = (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2) (w5/w6)^2
///      = (s^2 + w5/Q5 s + w5^2) / (s^2 + w6/Q6 s + w6^2)       upward step
template <typename Warp>
std::array<Iso2631Section, 4> iso2631_wk_sections_warped(Warp warp) {
  using namespace iso2631_detail;
  const double w1 = warp(2 * kPi * kF1), w2 = warp(2 * kPi * kF2), w3 = warp(2 * kPi * kF3),
               w4 = warp(2 * kPi * kF4), w5 = warp(2 * kPi * kF5), w6 = warp(2 * kPi * kF6);
  const double sqrt2 = std::sqrt(2.0);
  const Iso2631Section high_pass{1, 0, 0, 1, sqrt2 * w1, w1 * w1};
  const Iso2631Section low_pass{0, 0, w2 * w2, 1, sqrt2 * w2, w2 * w2};
  const Iso2631Section transition{0, w4 * w4 / w3, w4 * w4, 1, w4 / kQ4, w4 * w4};
  const Iso2631Section upward_step{1, w5 / kQ5, w5 * w5, 1, w6 / kQ6, w6 * w6};
  return {high_pass, low_pass, transition, upward_step};
}

}  // namespace aftc
