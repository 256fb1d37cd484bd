#include "aftc/model/discretize.hpp"

#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>
#include <stdexcept>

namespace aftc {

DiscreteStateSpace discretize_zoh(const StateSpace& sys, double T) {
  if (!(T > 0) || !std::isfinite(T)) {
    throw std::invalid_argument("discretize_zoh: sample time must be finite and > 0");
  }
  sys.check_dimensions("discretize_zoh");
  const Eigen::Index n = sys.states(), m = sys.inputs();
  Matrix aug = Matrix::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = sys.A * T;
  aug.topRightCorner(n, m) = sys.B * T;
  const Matrix E = aug.exp();  // scaling and squaring with Pade approximants
  DiscreteStateSpace d;
  d.Ad = E.topLeftCorner(n, n);
  d.Bd = E.topRightCorner(n, m);
  d.C = sys.C;
  d.D = sys.D;
  d.sample_time_s = T;
  return d;
}

}  // namespace aftc
