// The 4-DOF half-car active suspension (paper eq. 1-3, Appendix A; signs from docs/MODEL.md)
// and the augmented fault model (eq. 9).
//
//   x = [zs, zs', phi, phi', zuf, zur, zuf', zur']  (m, m/s, rad, rad/s, m, m, m/s, m/s)
//   d = [zrf, zrr] road heights [m],  u = [uf, ur] actuator forces [N]
//   x' = A x + B u + Bd d
//   y  = C1 x      = [zs', phi', zsf - zuf, zsr - zur]
//   z  = C2 x + D2 u = [zs'', phi'', zsf - zuf, zsr - zur, uf, ur]
// with zsf = zs - a phi, zsr = zs + b phi (phi > 0 lowers the front).
#pragma once

#include "aftc/model/state_space.hpp"
#include "aftc/config/vehicle_config.hpp"

namespace aftc {

constexpr int kStates = 8;
constexpr int kInputs = 2;
constexpr int kRoadInputs = 2;
constexpr int kMeasurements = 4;
constexpr int kPerformanceOutputs = 6;
constexpr int kFaults = 2;
constexpr int kAugmentedStates = kStates + kFaults;

struct HalfCarModel {
  VehicleParams params;
  Matrix A;   // 8x8
  Matrix B;   // 8x2
  Matrix Bd;  // 8x2
  Matrix C1;  // 4x8
  Matrix C2;  // 6x8
  Matrix D2;  // 6x2
  /// Tyre dynamic loads F_t = Ct x + Dt d = [ktf (zuf - zrf), ktr (zur - zrr)]  [N].
  Matrix Ct;  // 2x8
  Matrix Dt;  // 2x2
  /// The actuator lag the design assumes, F' = (u - F)/tau [s] (0 = ideal, F = u). The matrices
  /// above are the vehicle's alone (u is the applied force); vehicle_with_actuator and the
  /// design's generalised plants append one force state per actuator when it is > 0.
  double actuator_time_constant_s = 0;
};

/// Builds the half-car matrices from validated parameters (ideal actuator).
HalfCarModel build_halfcar_model(const VehicleParams& p);

/// The half-car with the actuator lag the design assumes (VehicleConfig::actuator's time
/// constant; the force and rate limits are not part of the linear model).
HalfCarModel build_halfcar_model(const VehicleConfig& c);

/// The vehicle seen from the controller: input the commanded force u, output y = C1 x.
///   tau = 0: x' = A x + B u.   tau > 0: states [x; F], x' = A x + B F, F' = (u - F)/tau.
/// Road inputs are left out. Throws nothing.
StateSpace vehicle_with_actuator(const HalfCarModel& model);

/// Augmented fault model (eq. 9) for a two-component actuator offset f = xf with xf' = delta and
/// fault gain M (Bf = B M, D2f = D2 M):
///   s = [x; xf],  s' = Aef s + Bef u + Fe w,  w = [d; delta],  y = Ce s,  f = Cef s.
struct AugmentedFaultModel {
  Matrix M;    // 2x2
  Matrix Aef;  // 10x10 = [[A, B M], [0, 0]]
  Matrix Bef;  // 10x2  = [B; 0]
  Matrix Ce;   // 4x10  = [C1, 0]
  Matrix Fe;   // 10x4  = [[Bd, 0], [0, I]]
  Matrix Cef;  // 2x10  = [0, I]
};

AugmentedFaultModel build_augmented_fault_model(const HalfCarModel& model, const Matrix& M);

/// The observer itself as a system with inputs [u (2); y (4)] and output s_hat (10):
///   s_hat' = (Aef - L Ce) s_hat + [Bef, L] [u; y].
/// Preconditions: L is n x p (10 x 4) (not checked). Throws nothing.
StateSpace observer_state_space(const AugmentedFaultModel& aug, const Matrix& L);

/// The observer with the actuator's known lag F' = (u - F)/tau in front of it: inputs [u; y],
/// states [s_hat (10); F_hat (2)] with
///   s_hat' = (Aef - L Ce) s_hat + Bef F_hat + L y,   F_hat' = (u - F_hat) / tau.
/// The estimation error obeys the same equation as without the lag (the modelled force is the
/// plant's force when the lag is as declared), so L and the verified norm of Theorem 1 hold
/// unchanged, and f_hat estimates the fault as the force applied beyond the lagged command.
/// tau_s <= 0: observer_state_space(aug, L). Throws nothing.
StateSpace observer_state_space_with_actuator(const AugmentedFaultModel& aug, const Matrix& L, double tau_s);

/// Static deflections [zsf - zuf, zsr - zur] and tyre compressions for a constant road offset
/// and constant actuator forces: the equilibrium x* solving A x* + B u + Bd d = 0.
Vector static_equilibrium(const HalfCarModel& model, const Vector& u, const Vector& d);

}  // namespace aftc
