#include "aftc/runtime/exact_integrator.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace aftc {

ExactIntegrator::ExactIntegrator(int states, int inputs) : n_(states), m_(inputs) {
  if (states <= 0 || states > kMaxStates || inputs <= 0 || inputs > kMaxInputs) {
    throw std::invalid_argument("exact integrator: 1..10 states and 1..6 inputs");
  }
  Ac_ = StateMatrix::Zero(n_, n_);
  Bc_ = InputMatrix::Zero(n_, m_);
}

void ExactIntegrator::set_system(const Key& key, const StateMatrix& Ac, const InputMatrix& Bc) noexcept {
  key_ = key;
  has_system_ = true;
  Ac_ = Ac;
  Bc_ = Bc;
}

const ExactIntegrator::Entry& ExactIntegrator::discretization(double h, double t_end) noexcept {
  const double tol = std::max(1e-9 * h, 8 * std::numeric_limits<double>::epsilon() * std::abs(t_end));
  for (const Entry& e : cache_) {
    if (e.used && e.key == key_ && std::abs(e.h - h) <= tol) return e;
  }
  constexpr int kMaxAug = kMaxStates + 2 * kMaxInputs;
  using AugMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxAug, kMaxAug>;
  const int N = n_ + 2 * m_;
  AugMatrix gen = AugMatrix::Zero(N, N);
  gen.topLeftCorner(n_, n_) = Ac_ * h;
  gen.block(0, n_, n_, m_) = Bc_ * h;
  gen.block(n_, n_ + m_, m_, m_).setIdentity();
  const AugMatrix ex = gen.exp();
  Entry& e = cache_[next_slot_];
  next_slot_ = (next_slot_ + 1) % kCache;
  e.key = key_;
  e.h = h;
  e.used = true;
  e.Phi = ex.topLeftCorner(n_, n_);
  e.G0 = ex.block(0, n_, n_, m_);
  e.G1 = ex.block(0, n_ + m_, n_, m_);
  ++exponentials_;
  return e;
}

void ExactIntegrator::advance(double h, double t_end, const InputVector& w0, const InputVector& w1, Vector& z) noexcept {
  const Entry& e = discretization(h, t_end);
  Vector next = e.Phi * z;
  next.noalias() += e.G0 * w0;
  next.noalias() += e.G1 * (w1 - w0);
  z = next;
  ++steps_;
}

}  // namespace aftc
