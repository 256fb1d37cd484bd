#include "aftc/model/halfcar_model.hpp"

#include <stdexcept>

namespace aftc {

HalfCarModel build_halfcar_model(const VehicleParams& p) {
  HalfCarModel m;
  m.params = p;
  // Suspension forces on the body, as rows over x and u:
  //   Ff = -kf (zs - a phi - zuf) - cf (zs' - a phi' - zuf') + uf
  //   Fr = -kr (zs + b phi - zur) - cr (zs' + b phi' - zur') + ur
  Eigen::Matrix<double, 1, kStates> Ff_x, Fr_x;
  Ff_x << -p.kf, -p.cf, p.a * p.kf, p.a * p.cf, p.kf, 0.0, p.cf, 0.0;
  Fr_x << -p.kr, -p.cr, -p.b * p.kr, -p.b * p.cr, 0.0, p.kr, 0.0, p.cr;
  Eigen::Matrix<double, 1, kInputs> Ff_u(1.0, 0.0), Fr_u(0.0, 1.0);

  m.A = Matrix::Zero(kStates, kStates);
  m.B = Matrix::Zero(kStates, kInputs);
  m.Bd = Matrix::Zero(kStates, kRoadInputs);
  // kinematics
  m.A(0, 1) = 1.0;
  m.A(2, 3) = 1.0;
  m.A(4, 6) = 1.0;
  m.A(5, 7) = 1.0;
  // ms zs'' = Ff + Fr
  m.A.row(1) = (Ff_x + Fr_x) / p.ms;
  m.B.row(1) = (Ff_u + Fr_u) / p.ms;
  // Iy phi'' = -a Ff + b Fr
  m.A.row(3) = (-p.a * Ff_x + p.b * Fr_x) / p.Iy;
  m.B.row(3) = (-p.a * Ff_u + p.b * Fr_u) / p.Iy;
  // muf zuf'' = -Ff - ktf (zuf - zrf)
  m.A.row(6) = -Ff_x / p.muf;
  m.A(6, 4) -= p.ktf / p.muf;
  m.B.row(6) = -Ff_u / p.muf;
  m.Bd(6, 0) = p.ktf / p.muf;
  // mur zur'' = -Fr - ktr (zur - zrr)
  m.A.row(7) = -Fr_x / p.mur;
  m.A(7, 5) -= p.ktr / p.mur;
  m.B.row(7) = -Fr_u / p.mur;
  m.Bd(7, 1) = p.ktr / p.mur;

  // Deflections zsf - zuf = zs - a phi - zuf, zsr - zur = zs + b phi - zur.
  Eigen::Matrix<double, 1, kStates> defl_f, defl_r;
  defl_f << 1.0, 0.0, -p.a, 0.0, -1.0, 0.0, 0.0, 0.0;
  defl_r << 1.0, 0.0, p.b, 0.0, 0.0, -1.0, 0.0, 0.0;

  m.C1 = Matrix::Zero(kMeasurements, kStates);
  m.C1(0, 1) = 1.0;
  m.C1(1, 3) = 1.0;
  m.C1.row(2) = defl_f;
  m.C1.row(3) = defl_r;

  m.C2 = Matrix::Zero(kPerformanceOutputs, kStates);
  m.D2 = Matrix::Zero(kPerformanceOutputs, kInputs);
  m.C2.row(0) = m.A.row(1);
  m.C2.row(1) = m.A.row(3);
  m.C2.row(2) = defl_f;
  m.C2.row(3) = defl_r;
  m.D2.row(0) = m.B.row(1);
  m.D2.row(1) = m.B.row(3);
  m.D2(4, 0) = 1.0;
  m.D2(5, 1) = 1.0;

  m.Ct = Matrix::Zero(2, kStates);
  m.Dt = Matrix::Zero(2, kRoadInputs);
  m.Ct(0, 4) = p.ktf;
  m.Ct(1, 5) = p.ktr;
  m.Dt(0, 0) = -p.ktf;
  m.Dt(1, 1) = -p.ktr;
  return m;
}

AugmentedFaultModel build_augmented_fault_model(const HalfCarModel& model, const Matrix& M) {
  if (M.rows() != kInputs || M.cols() != kFaults) {
    throw std::invalid_argument("build_augmented_fault_model: M must be 2x2");
  }
  AugmentedFaultModel g;
  g.M = M;
  g.Aef = Matrix::Zero(kAugmentedStates, kAugmentedStates);
  g.Aef.topLeftCorner(kStates, kStates) = model.A;
  g.Aef.topRightCorner(kStates, kFaults) = model.B * M;
  g.Bef = Matrix::Zero(kAugmentedStates, kInputs);
  g.Bef.topRows(kStates) = model.B;
  g.Ce = Matrix::Zero(kMeasurements, kAugmentedStates);
  g.Ce.leftCols(kStates) = model.C1;
  g.Fe = Matrix::Zero(kAugmentedStates, kRoadInputs + kFaults);
  g.Fe.topLeftCorner(kStates, kRoadInputs) = model.Bd;
  g.Fe.bottomRightCorner(kFaults, kFaults) = Matrix::Identity(kFaults, kFaults);
  g.Cef = Matrix::Zero(kFaults, kAugmentedStates);
  g.Cef.rightCols(kFaults) = Matrix::Identity(kFaults, kFaults);
  return g;
}

Vector static_equilibrium(const HalfCarModel& model, const Vector& u, const Vector& d) {
  return model.A.fullPivLu().solve(-(model.B * u + model.Bd * d));
}

StateSpace observer_state_space(const AugmentedFaultModel& aug, const Matrix& L) {
  const Eigen::Index n = aug.Aef.rows(), nu = aug.Bef.cols(), ny = aug.Ce.rows();
  StateSpace o;
  o.A = aug.Aef - L * aug.Ce;
  o.B = Matrix(n, nu + ny);
  o.B << aug.Bef, L;
  o.C = Matrix::Identity(n, n);
  o.D = Matrix::Zero(n, nu + ny);
  return o;
}

HalfCarModel build_halfcar_model(const VehicleConfig& c) {
  HalfCarModel m = build_halfcar_model(c.vehicle);
  m.actuator_time_constant_s = c.actuator.time_constant_s;
  return m;
}

StateSpace vehicle_with_actuator(const HalfCarModel& model) {
  const double tau = model.actuator_time_constant_s;
  if (!(tau > 0)) return StateSpace{model.A, model.B, model.C1, Matrix::Zero(kMeasurements, kInputs)};
  constexpr int n = kStates + kInputs;
  StateSpace s;
  s.A = Matrix::Zero(n, n);
  s.A.topLeftCorner(kStates, kStates) = model.A;
  s.A.topRightCorner(kStates, kInputs) = model.B;
  s.A.bottomRightCorner(kInputs, kInputs) = -Matrix::Identity(kInputs, kInputs) / tau;
  s.B = Matrix::Zero(n, kInputs);
  s.B.bottomRows(kInputs) = Matrix::Identity(kInputs, kInputs) / tau;
  s.C = Matrix::Zero(kMeasurements, n);
  s.C.leftCols(kStates) = model.C1;
  s.D = Matrix::Zero(kMeasurements, kInputs);
  return s;
}

StateSpace observer_state_space_with_actuator(const AugmentedFaultModel& aug, const Matrix& L, double tau_s) {
  if (!(tau_s > 0)) return observer_state_space(aug, L);
  const StateSpace o = observer_state_space(aug, L);
  const Eigen::Index n = o.A.rows(), nu = aug.Bef.cols(), ny = aug.Ce.rows(), na = n + nu;
  StateSpace a;
  a.A = Matrix::Zero(na, na);
  a.A.topLeftCorner(n, n) = o.A;
  a.A.topRightCorner(n, nu) = aug.Bef;  // the modelled actuator force drives the observer
  a.A.bottomRightCorner(nu, nu) = -Matrix::Identity(nu, nu) / tau_s;
  a.B = Matrix::Zero(na, nu + ny);
  a.B.topRightCorner(n, ny) = L;
  a.B.bottomLeftCorner(nu, nu) = Matrix::Identity(nu, nu) / tau_s;
  a.C = Matrix::Identity(na, na);
  a.D = Matrix::Zero(na, nu + ny);
  return a;
}


}  // namespace aftc
