// Exact discretization of a linear time-invariant system over one interval, with its input held
// first-order (affine) over the interval:
//
//   z' = Ac z + Bc w(t),   w(t0 + s) = w0 + (s / h) (w1 - w0),  0 <= s <= h
//   z(t0 + h) = Phi z(t0) + G0 w0 + G1 (w1 - w0)
//
// with Phi, G0, G1 read from one matrix exponential of the augmented generator
//
//        | Ac h  Bc h  0 |     | Phi  G0  G1 |
//   exp( |  0     0    I | ) = |  0   I   I  |      (n + 2 m square; Eigen's MatrixFunctions)
//        |  0     0    0 |     |  0   0   I  |
//
// (the input and its slope are extra states: w' = (w1 - w0) / h, (w1 - w0)' = 0). The result is
// exact, up to the rounding of the exponential, whenever w is affine on the interval.
// Discretizations are cached per (system, interval length): a run at a fixed loop period computes
// a handful of exponentials; advance() on a cached interval does not allocate.
#pragma once

#include <Eigen/Dense>
#include <array>

namespace aftc {

class ExactIntegrator {
 public:
  static constexpr int kMaxStates = 10;  ///< the half-car's 8 and the actuator lag's 2
  static constexpr int kMaxInputs = 6;
  using StateMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxStates, kMaxStates>;
  using InputMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxStates, kMaxInputs>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStates, 1>;
  using InputVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxInputs, 1>;

  /// Throws std::invalid_argument unless 0 < states <= kMaxStates and 0 < inputs <= kMaxInputs.
  ExactIntegrator(int states, int inputs);

  /// The values the system's matrices are built from (e.g. actuator gains): equal keys must mean
  /// equal matrices, so that cached discretizations are reused.
  using Key = std::array<double, 2>;
  /// The system z' = Ac z + Bc w from here on, identified by its key.
  void set_system(const Key& key, const StateMatrix& Ac, const InputMatrix& Bc) noexcept;
  /// Whether a system was set and its key.
  bool has_system() const noexcept { return has_system_; }
  const Key& key() const noexcept { return key_; }

  /// z <- z(t0 + h) over an interval of length h > 0 with w affine from w0 to w1.
  /// A cached discretization is used for an h within rounding of a cached one (relative 1e-9 of
  /// h, or 8 ulp of t_end, whichever is larger: the interval ends are sums of times).
  void advance(double h, double t_end, const InputVector& w0, const InputVector& w1, Vector& z) noexcept;

  /// Intervals advanced so far, and matrix exponentials computed.
  long steps() const noexcept { return steps_; }
  long exponentials() const noexcept { return exponentials_; }

 private:
  struct Entry {
    Key key{};
    double h = 0;
    bool used = false;
    StateMatrix Phi;
    InputMatrix G0, G1;
  };
  const Entry& discretization(double h, double t_end) noexcept;
  int n_, m_;
  Key key_{};
  bool has_system_ = false;
  StateMatrix Ac_;
  InputMatrix Bc_;
  static constexpr int kCache = 8;
  std::array<Entry, kCache> cache_;
  int next_slot_ = 0;
  long steps_ = 0, exponentials_ = 0;
};

}  // namespace aftc
