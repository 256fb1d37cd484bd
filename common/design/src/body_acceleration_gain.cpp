// body_acceleration_gain (comfort_synthesis.hpp): the body's acceleration response of a loop of
// the vehicle, its actuator and a controller, at one frequency.
#include "aftc/design/comfort_synthesis.hpp"

#include <cmath>

namespace aftc {

namespace {
/// zs'' as seen from the command u: D2 u with the ideal actuator, nothing behind a lag.
Matrix model_force_row(const HalfCarModel& m, Eigen::Index lag_states) {
  return lag_states ? Matrix::Zero(1, kInputs) : Matrix(m.D2.row(0));
}
}  // namespace

double body_acceleration_gain(const HalfCarModel& m, const Controller* K, double frequency_hz) {
  const StateSpace p = vehicle_with_actuator(m);  // [x; F] behind the model's actuator lag
  const Eigen::Index np = p.A.rows(), na = np - kStates, nk = K ? K->Ac.rows() : 0;
  Matrix c = Matrix::Zero(1, np), du = model_force_row(m, na);  // zs'' = c [x; F] + du u
  c.leftCols(kStates) = m.C2.row(0);
  if (na) c.rightCols(na) = m.D2.row(0);
  StateSpace s;
  s.A = Matrix::Zero(np + nk, np + nk);
  s.A.topLeftCorner(np, np) = p.A;
  s.B = Matrix::Zero(np + nk, 1);
  s.B.topRows(kStates) = m.Bd * Vector::Ones(kRoadInputs);
  s.C = Matrix::Zero(1, np + nk);
  s.C.leftCols(np) = c;
  s.D = Matrix::Zero(1, 1);
  if (K) {
    s.A.topLeftCorner(np, np) += p.B * K->Dc * p.C;
    s.A.topRightCorner(np, nk) = p.B * K->Cc;
    s.A.bottomLeftCorner(nk, np) = K->Bc * p.C;
    s.A.bottomRightCorner(nk, nk) = K->Ac;
    s.C.leftCols(np) += du * K->Dc * p.C;
    s.C.rightCols(nk) = du * K->Cc;
  }
  return std::abs(s.frequency_response(2 * M_PI * frequency_hz)(0, 0));
}

}  // namespace aftc
