#include "aftc/model/discretize.hpp"
#include "aftc/model/state_space.hpp"

#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <cmath>
#include <string>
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

StateSpace continuous_equivalent_zoh(const DiscreteStateSpace& d) {
  const double T = d.sample_time_s;
  if (!(T > 0) || !std::isfinite(T)) {
    throw std::invalid_argument("continuous_equivalent_zoh: sample time must be finite and > 0");
  }
  const Eigen::Index n = d.Ad.rows(), m = d.Bd.cols();
  if (n > 0) {
    const Eigen::VectorXcd ev = eigenvalues(d.Ad);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double scale = std::max(1.0, std::abs(ev(i)));
      if (ev(i).real() <= 0 && std::abs(ev(i).imag()) <= 1e-12 * scale) {
        throw std::domain_error("Ad has the eigenvalue " + std::to_string(ev(i).real()) +
                                " on the closed negative real axis: no continuous equivalent (matrix logarithm)");
      }
    }
  }
  Matrix aug = Matrix::Identity(n + m, n + m);
  aug.topLeftCorner(n, n) = d.Ad;
  aug.topRightCorner(n, m) = d.Bd;
  const Matrix logm = aug.log() / T;
  return StateSpace{logm.topLeftCorner(n, n), logm.topRightCorner(n, m), d.C, d.D};
}

}  // namespace aftc
