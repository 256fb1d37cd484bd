// ISO 2631-1:1997 Annex A frequency weighting Wk (vertical whole-body vibration, seated): the
// analog sections and the continuous response. Used by the comfort design (as a state-space
// weight) and by the run metrics (as a digital filter, aftc/sim/metrics.hpp).
#pragma once

#include <array>
#include <complex>

namespace aftc {

/// Upper band limit f2 of Wk [Hz].
constexpr double kIso2631BandLimitHighHz = 100.0;

/// ISO 2631-1:1997 Annex A weighting Wk (vertical whole-body, seated), as a continuous
/// transfer function: band limiting (f1 = 0.4 Hz, f2 = 100 Hz, Q = 1/sqrt 2) times the
/// acceleration-velocity transition (f3 = f4 = 12.5 Hz, Q4 = 0.63) times the upward step
/// (f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91).
std::complex<double> iso2631_wk_response(double frequency_hz);

/// One analog section (b2 s^2 + b1 s + b0) / (a2 s^2 + a1 s + a0) of Wk, s in rad/s.
struct Iso2631Section {
  double b2, b1, b0, a2, a1, a0;
};
/// The four sections of Wk, in this order: band-limiting high pass, band-limiting low pass,
/// acceleration-velocity transition, upward step (their product is iso2631_wk_response).
std::array<Iso2631Section, 4> iso2631_wk_sections();

/// The same four sections with every corner frequency w replaced by warp(w) [rad/s] (the digital
/// filter prewarps them for the bilinear transform).
template <typename Warp>
std::array<Iso2631Section, 4> iso2631_wk_sections_warped(Warp warp);

}  // namespace aftc

#include "aftc/model/iso2631_impl.hpp"
