// The single-actuator controllers of a design (LoopGains::single_actuator), sampled at the loop
// rate (exact ZOH) and stepped every sample, so that either can take over its actuator at once
// (bumpless: its state has followed the measurements all along) when the other one is stuck.
// Pure; step() is noexcept and does not allocate.
//   xs_i[k+1] = Ad_i xs_i[k] + Bd_i [y_k; d_j,k],   u_i,k = C_i xs_i[k] + D_i [y_k; d_j,k]
// with d_j the stuck force of the other actuator j in fault units (stuck_force_n / M_jj; 0 while
// it is not isolated as stuck).
#pragma once

#include <Eigen/Core>
#include <array>

#include "aftc/model/gains.hpp"
#include "aftc/model/halfcar_model.hpp"

namespace aftc {

class SingleActuatorControl {
 public:
  /// Throws std::invalid_argument for a bad rate or a controller of other dimensions than
  /// 12 states (14 when designed behind an actuator lag), 5 inputs, 1 output.
  SingleActuatorControl(const LoopGains& gains, double rate_hz);
  void reset() noexcept;
  bool available(int i) const noexcept { return available_[i]; }
  /// One sample: y_k and the other actuator's stuck force [N] per actuator (stuck_force_n[j]
  /// is used by the controller of i = 1 - j; 0: not stuck). u[i]: 0 where none is available.
  void step(const std::array<double, kMeasurements>& y, const std::array<double, 2>& stuck_force_n,
            std::array<double, 2>& u) noexcept;

 private:
  static constexpr int kOrder = kStates + 4;              // the paper's weighting: W1, W2
  static constexpr int kMaxOrder = kOrder + kInputs;     // and the actuator lag's states
  static constexpr int kIn = kMeasurements + 1;
  // Sized at construction within fixed storage: step() does not allocate.
  using StateMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxOrder, kMaxOrder>;
  using InputMatrix = Eigen::Matrix<double, Eigen::Dynamic, kIn, 0, kMaxOrder, kIn>;
  using OutputRow = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxOrder>;
  using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxOrder, 1>;
  std::array<bool, 2> available_{false, false};
  std::array<StateMatrix, 2> Ad_;
  std::array<InputMatrix, 2> Bd_;
  std::array<OutputRow, 2> C_;
  std::array<Eigen::Matrix<double, 1, kIn>, 2> D_;
  std::array<StateVector, 2> x_, x_next_;
  std::array<double, 2> fault_unit_n_{1, 1};  // M_jj
};

}  // namespace aftc
