// Exact zero-order-hold discretization by the matrix exponential:
//   x[k+1] = Ad x[k] + Bd u[k],  y[k] = C x[k] + D u[k],
//   [[Ad, Bd], [0, I]] = expm([[A, B], [0, 0]] * T).
#pragma once

#include "aftc/model/state_space.hpp"

namespace aftc {

struct DiscreteStateSpace {
  Matrix Ad, Bd, C, D;
  double sample_time_s = 0;
};

/// Preconditions: sample_time_s > 0 and finite. Throws std::invalid_argument otherwise.
DiscreteStateSpace discretize_zoh(const StateSpace& sys, double sample_time_s);

/// The inverse of discretize_zoh: the continuous system whose exact ZOH is `d`, by the principal
/// matrix logarithm  [[A, B], [0, 0]] T = log([[Ad, Bd], [0, I]])  (C and D unchanged). It exists
/// (real) only if no eigenvalue of Ad lies on the closed negative real axis: throws
/// std::domain_error naming the eigenvalue otherwise, std::invalid_argument for a bad sample time.
StateSpace continuous_equivalent_zoh(const DiscreteStateSpace& d);

}  // namespace aftc
