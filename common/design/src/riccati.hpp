// Private: the continuous algebraic Riccati equation by SLICOT SB02MD (Schur method).
#pragma once

#include <string>

#include "aftc/model/state_space.hpp"

namespace aftc {

/// The stabilising solution X = X' of  Q + A' X + X A - X G X = 0  (G, Q symmetric).
/// Preconditions: A, G, Q square of one size (else std::invalid_argument).
/// Throws DesignError naming `what` if SB02MD fails (no stabilising solution) or the residual
/// exceeds 1e-8 of the equation's scale.
Matrix solve_care(const Matrix& A, const Matrix& G, const Matrix& Q, const std::string& what);

}  // namespace aftc
