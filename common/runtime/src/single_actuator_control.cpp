#include "aftc/runtime/single_actuator_control.hpp"

#include <stdexcept>
#include <string>

#include "aftc/model/sampled_gains.hpp"

namespace aftc {

SingleActuatorControl::SingleActuatorControl(const LoopGains& gains, double rate_hz) {
  for (int i = 0; i < 2; ++i) {
    x_[i].setZero(0);
    x_next_[i].setZero(0);
    Ad_[i].setZero(0, 0);
    Bd_[i].setZero(0, kIn);
    C_[i].setZero(1, 0);
    D_[i].setZero();
    fault_unit_n_[i] = gains.M.rows() == 2 ? gains.M(i, i) : 1.0;
    if (!gains.has_single_actuator(i)) continue;
    const Controller& K = gains.single_actuator[i];
    const Eigen::Index n = K.Ac.rows();
    if ((n != kOrder && n != kMaxOrder) || K.Bc.cols() != kIn || K.Cc.rows() != 1 || K.Dc.cols() != kIn) {
      throw std::invalid_argument("single-actuator controller: must have 12 states (14 behind an actuator lag), "
                                  "5 inputs and 1 output, not " + std::to_string(n) + " states");
    }
    x_[i].setZero(n);
    x_next_[i].setZero(n);
    const DiscreteStateSpace d = sampled_controller(K, rate_hz);
    Ad_[i] = d.Ad;
    Bd_[i] = d.Bd;
    C_[i] = d.C;
    D_[i] = d.D;
    available_[i] = true;
  }
}

void SingleActuatorControl::reset() noexcept {
  for (auto& x : x_) x.setZero();
}

void SingleActuatorControl::step(const std::array<double, kMeasurements>& y, const std::array<double, 2>& stuck_force_n,
                                 std::array<double, 2>& u) noexcept {
  for (int i = 0; i < 2; ++i) {
    u[i] = 0;
    if (!available_[i]) continue;
    const int j = 1 - i;
    Eigen::Matrix<double, kIn, 1> in;
    in << y[0], y[1], y[2], y[3], stuck_force_n[j] / fault_unit_n_[j];
    u[i] = (C_[i] * x_[i] + D_[i] * in)(0, 0);
    x_next_[i].noalias() = Ad_[i] * x_[i];
    x_next_[i].noalias() += Bd_[i] * in;
    x_[i].swap(x_next_[i]);
  }
}

}  // namespace aftc
