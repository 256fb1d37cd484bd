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

}  // namespace aftc
