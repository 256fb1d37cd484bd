// H-infinity norm of a stable continuous-time system, computed two independent ways:
// SLICOT AB13DD (Bruinsma-Steinbuch) and a log-spaced frequency sweep refined by golden section.
#pragma once

#include "aftc/model/state_space.hpp"

namespace aftc {

struct HinfNorm {
  double norm = 0.0;                ///< sup_w sigma_max(G(jw))
  double peak_frequency_rad_s = 0;  ///< where it is attained (inf if at infinite frequency)
};

/// ||G||_inf by SLICOT AB13DD (JOBE='I', EQUIL='S'). Precondition: A is Hurwitz (the L-infinity
/// norm equals the H-infinity norm only then; callers check stability first).
/// Throws DesignError when AB13DD reports INFO != 0.
HinfNorm hinf_norm_ab13dd(const StateSpace& sys, double tolerance = 1e-10);

/// sup over a log-spaced grid [w_min, w_max] (points per decade) of sigma_max(G(jw)), refined by
/// golden-section search around the best grid point. Independent of SLICOT (Eigen only).
HinfNorm hinf_norm_sweep(const StateSpace& sys, double w_min_rad_s, double w_max_rad_s,
                         int points_per_decade = 200);

}  // namespace aftc
