// Theorem 1's observer LMI with a gain-bounding objective, solved with DSDP 5.8.
//
// Decision variables (n = 10 augmented states, p = 4 measurements, q = 8 inputs of w~, r = 2
// fault outputs):  P1 (n x n symmetric), Y1 (n x p), Z (p x p symmetric).
//
//   minimise   trace(P1) + w trace(Z)
//   subject to P1 - eps_P I >= 0                                                  (block 0, n)
//              -[[Aef'P1 + P1 Aef - Ce'Y1' - Y1 Ce,  P1 Fe~ - Y1 De,  Cef'],
//                [*,                                 -beta^2 I,       0   ],
//                [*,                                 *,               -I  ]] - eps_M I >= 0
//                                                                         (block 1, n + q + r)
//              [[Z, Y1'], [Y1, P1]] >= 0                                      (block 2, p + n)
//   L = P1^-1 Y1
//
// with Fe~ = [Fe, 0] (n x q), De = [0, eps_obs I] (p x q), i.e. w~ = [d, delta, v], and strictness
// margins eps_P = eps_M = 1e-6 (both are active at the optimum: P1's smallest eigenvalue is
// eps_P, so P1 is ill-conditioned, ~4e9 on the paper model, and L is best verified afterwards by
// the caller's H-infinity norm check). The last constraint is the Schur complement of
// Z >= Y1' P1^-1 Y1 = L' P1 L: it bounds the gain, without which min trace(P1) is ill-posed (the
// LMI admits arbitrarily large gains).
//
// DSDP solves the dual form  max b'y  s.t.  C_j - sum_i y_i A_ij >= 0  for each block j, so each
// block is written as C_j - sum_i y_i A_ij with b = -(objective coefficients).
// The DSDP variable vector y (1-based in DSDP, 0-based here) is ordered
//   y[0 .. 54]    vech(P1): P1(i, j), i >= j, lower triangle row by row, index i(i+1)/2 + j
//   y[55 .. 94]   vec(Y1):  Y1(i, k), column-major, index 55 + i + n k
//   y[95 .. 104]  vech(Z):  Z(i, j),  i >= j, index 95 + i(i+1)/2 + j
// Data matrices are passed in DSDP's packed symmetric format (lower triangle row by row, the same
// index rule), and DSDP keeps pointers into them until DSDPDestroy.
//
// DSDP's own status is necessary but not sufficient (it can report "feasible" while the LMI is
// violated), so the returned point is re-checked with Eigen's symmetric eigensolver.

#include <dsdp/dsdp5.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "aftc/config/config_error.hpp"
#include "aftc/design/observer_synthesis.hpp"

namespace aftc {
namespace {

constexpr int kNoiseInputs = kMeasurements;                             // v
constexpr int kObserverInputs = kRoadInputs + kFaults + kNoiseInputs;   // w~ = [d, delta, v]
constexpr int kLmiSize = kAugmentedStates + kObserverInputs + kFaults;  // 20
constexpr int kGainBlockSize = kMeasurements + kAugmentedStates;        // 14

constexpr int kP1Count = kAugmentedStates * (kAugmentedStates + 1) / 2;  // 55
constexpr int kY1Count = kAugmentedStates * kMeasurements;               // 40
constexpr int kZCount = kMeasurements * (kMeasurements + 1) / 2;         // 10
constexpr int kY1Offset = kP1Count;
constexpr int kZOffset = kP1Count + kY1Count;
constexpr int kVariableCount = kP1Count + kY1Count + kZCount;  // 105

enum Block : int { kPositivityBlock = 0, kLmiBlock = 1, kGainBlock = 2, kBlockCount = 3 };

/// Strictness margins: P1 >= kPositivityMargin I and LMI <= -kLmiMargin I.
constexpr double kPositivityMargin = 1e-6;
constexpr double kLmiMargin = 1e-6;

int packed_index(int row, int col) {  // row >= col
  return row * (row + 1) / 2 + col;
}

/// Symmetric matrix with ones at (i, j) and (j, i): the basis element of a symmetric variable.
Matrix symmetric_unit(int size, int i, int j) {
  Matrix E = Matrix::Zero(size, size);
  E(i, j) = 1.0;
  E(j, i) = 1.0;
  return E;
}

/// Nonzeros of a symmetric matrix in DSDP's packed format. DSDP keeps pointers to these arrays
/// until DSDPDestroy, so instances must outlive the solver.
struct PackedSymmetricMatrix {
  std::vector<int> index;
  std::vector<double> value;

  explicit PackedSymmetricMatrix(const Matrix& S) {
    for (int row = 0; row < S.rows(); ++row) {
      for (int col = 0; col <= row; ++col) {
        if (S(row, col) != 0.0) {
          index.push_back(packed_index(row, col));
          value.push_back(S(row, col));
        }
      }
    }
  }
};

struct BlockData {
  int block;
  int variable;  // DSDP numbering: 0 is the constant C_j, 1..m the y_i
  int size;
  PackedSymmetricMatrix matrix;
};

/// Owns a DSDP solver and destroys it on every path.
class DsdpSolver {
 public:
  explicit DsdpSolver(int variable_count) {
    const int info = DSDPCreate(variable_count, &solver_);
    if (info != 0 || solver_ == nullptr) {
      if (solver_ != nullptr) DSDPDestroy(solver_);  // the destructor does not run on a throw
      throw DesignError("lmi_observer_gain: DSDPCreate failed with error code " +
                        std::to_string(info));
    }
  }
  ~DsdpSolver() {
    if (solver_ != nullptr) DSDPDestroy(solver_);
  }
  DsdpSolver(const DsdpSolver&) = delete;
  DsdpSolver& operator=(const DsdpSolver&) = delete;

  DSDP get() const { return solver_; }

 private:
  DSDP solver_ = nullptr;
};

void check_dsdp(int info, const char* call) {
  if (info != 0) {
    throw DesignError(std::string("lmi_observer_gain: DSDP call ") + call +
                      " returned error code " + std::to_string(info));
  }
}

const char* describe(DSDPTerminationReason reason) {
  switch (reason) {
    case DSDP_CONVERGED:
      return "converged";
    case DSDP_INFEASIBLE_START:
      return "infeasible start";
    case DSDP_SMALL_STEPS:
      return "short steps (numerical difficulties)";
    case DSDP_INDEFINITE_SCHUR_MATRIX:
      return "indefinite Schur matrix";
    case DSDP_MAX_IT:
      return "iteration limit reached";
    case DSDP_NUMERICAL_ERROR:
      return "numerical error";
    case DSDP_UPPERBOUND:
      return "objective bound reached";
    case DSDP_USER_TERMINATION:
      return "user termination";
    case CONTINUE_ITERATING:
      return "not finished";
  }
  return "unknown reason";
}

const char* describe(DSDPSolutionType type) {
  switch (type) {
    case DSDP_PDUNKNOWN:
      return "feasibility unknown";
    case DSDP_PDFEASIBLE:
      return "primal and dual feasible";
    case DSDP_UNBOUNDED:
      return "dual unbounded (primal infeasible)";
    case DSDP_INFEASIBLE:
      return "dual infeasible (LMI infeasible)";
  }
  return "unknown solution type";
}

/// Linear part of the LMI matrix for given P1, Y1:
///   [[Aef'P1 + P1 Aef - Ce'Y1' - Y1 Ce, P1 Fe~ - Y1 De, 0], [*, 0, 0], [*, *, 0]].
Matrix lmi_linear_part(const AugmentedFaultModel& aug, const Matrix& FeT, const Matrix& De,
                       const Matrix& P1, const Matrix& Y1) {
  constexpr int n = kAugmentedStates;
  Matrix M = Matrix::Zero(kLmiSize, kLmiSize);
  M.topLeftCorner(n, n) =
      aug.Aef.transpose() * P1 + P1 * aug.Aef - aug.Ce.transpose() * Y1.transpose() - Y1 * aug.Ce;
  const Matrix coupling = P1 * FeT - Y1 * De;
  M.block(0, n, n, kObserverInputs) = coupling;
  M.block(n, 0, kObserverInputs, n) = coupling.transpose();
  return M;
}

/// Constant part of the LMI matrix  [[0, 0, Cef'], [*, -beta^2 I, 0], [*, *, -I]].
Matrix lmi_constant_part(const AugmentedFaultModel& aug, double beta) {
  constexpr int n = kAugmentedStates;
  Matrix M = Matrix::Zero(kLmiSize, kLmiSize);
  M.block(0, n + kObserverInputs, n, kFaults) = aug.Cef.transpose();
  M.block(n + kObserverInputs, 0, kFaults, n) = aug.Cef;
  M.block(n, n, kObserverInputs, kObserverInputs) =
      -beta * beta * Matrix::Identity(kObserverInputs, kObserverInputs);
  M.bottomRightCorner(kFaults, kFaults) = -Matrix::Identity(kFaults, kFaults);
  return M;
}

/// [[Z, Y1'], [Y1, P1]].
Matrix gain_block(const Matrix& P1, const Matrix& Y1, const Matrix& Z) {
  Matrix G(kGainBlockSize, kGainBlockSize);
  G << Z, Y1.transpose(), Y1, P1;
  return G;
}

/// All data matrices C_j (variable 0) and A_ij (variables 1..m), nonzero ones only.
std::vector<BlockData> build_sdp_data(const AugmentedFaultModel& aug, const Matrix& FeT,
                                      const Matrix& De, double beta) {
  constexpr int n = kAugmentedStates;
  constexpr int p = kMeasurements;
  std::vector<BlockData> data;
  data.reserve(3 * kVariableCount + kBlockCount);
  auto add = [&data](int block, int variable, const Matrix& S) {
    PackedSymmetricMatrix packed(S);
    if (!packed.index.empty()) {
      data.push_back({block, variable, static_cast<int>(S.rows()), std::move(packed)});
    }
  };

  // Constants: P1 - eps_P I >= 0  ->  C = -eps_P I;  -LMI - eps_M I >= 0  ->  C = -M0 - eps_M I.
  add(kPositivityBlock, 0, -kPositivityMargin * Matrix::Identity(n, n));
  add(kLmiBlock, 0,
      -lmi_constant_part(aug, beta) - kLmiMargin * Matrix::Identity(kLmiSize, kLmiSize));

  const Matrix zero_y1 = Matrix::Zero(n, p);
  const Matrix zero_p1 = Matrix::Zero(n, n);
  const Matrix zero_z = Matrix::Zero(p, p);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      const int variable = 1 + packed_index(i, j);
      const Matrix E = symmetric_unit(n, i, j);
      add(kPositivityBlock, variable, -E);
      add(kLmiBlock, variable, lmi_linear_part(aug, FeT, De, E, zero_y1));
      add(kGainBlock, variable, -gain_block(E, zero_y1, zero_z));
    }
  }
  for (int k = 0; k < p; ++k) {
    for (int i = 0; i < n; ++i) {
      const int variable = 1 + kY1Offset + i + n * k;
      Matrix G = Matrix::Zero(n, p);
      G(i, k) = 1.0;
      add(kLmiBlock, variable, lmi_linear_part(aug, FeT, De, zero_p1, G));
      add(kGainBlock, variable, -gain_block(zero_p1, G, zero_z));
    }
  }
  for (int i = 0; i < p; ++i) {
    for (int j = 0; j <= i; ++j) {
      const int variable = 1 + kZOffset + packed_index(i, j);
      add(kGainBlock, variable, -gain_block(zero_p1, zero_y1, symmetric_unit(p, i, j)));
    }
  }
  return data;
}

Matrix unpack_symmetric(const std::vector<double>& y, int offset, int size) {
  Matrix S(size, size);
  for (int i = 0; i < size; ++i) {
    for (int j = 0; j <= i; ++j) {
      S(i, j) = y[offset + packed_index(i, j)];
      S(j, i) = S(i, j);
    }
  }
  return S;
}

/// Compact scientific formatting for messages (std::to_string would print tiny values as 0).
std::string format_number(double value) {
  std::ostringstream out;
  out << std::setprecision(4) << value;
  return out.str();
}

void check_finite(double value, const char* name) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string("lmi_observer_gain: ") + name + " must be finite");
  }
}

}  // namespace

namespace {

/// The objective (max b'y, b = -(coefficients of trace(P1) + w trace(Z))) and the three SDP
/// blocks of the problem.
void load_problem(DSDP dsdp, const std::vector<BlockData>& data, double gain_weight) {
  constexpr int n = kAugmentedStates;
  constexpr int p = kMeasurements;
  for (int i = 0; i < n; ++i) {
    check_dsdp(DSDPSetDualObjective(dsdp, 1 + packed_index(i, i), -1.0), "DSDPSetDualObjective");
  }
  for (int i = 0; i < p; ++i) {
    check_dsdp(DSDPSetDualObjective(dsdp, 1 + kZOffset + packed_index(i, i), -gain_weight),
               "DSDPSetDualObjective");
  }

  SDPCone cone = nullptr;
  check_dsdp(DSDPCreateSDPCone(dsdp, kBlockCount, &cone), "DSDPCreateSDPCone");
  check_dsdp(SDPConeSetBlockSize(cone, kPositivityBlock, n), "SDPConeSetBlockSize");
  check_dsdp(SDPConeSetBlockSize(cone, kLmiBlock, kLmiSize), "SDPConeSetBlockSize");
  check_dsdp(SDPConeSetBlockSize(cone, kGainBlock, kGainBlockSize), "SDPConeSetBlockSize");
  for (const BlockData& d : data) {
    check_dsdp(
        SDPConeSetASparseVecMat(cone, d.block, d.variable, d.size, 1.0, 0, d.matrix.index.data(),
                                d.matrix.value.data(), static_cast<int>(d.matrix.index.size())),
        "SDPConeSetASparseVecMat");
  }

}

/// Throws DesignError unless DSDP converged to a primal-dual feasible point with r = 0.
void require_converged(DSDP dsdp) {
  DSDPTerminationReason reason = CONTINUE_ITERATING;
  check_dsdp(DSDPStopReason(dsdp, &reason), "DSDPStopReason");
  if (reason != DSDP_CONVERGED) {
    throw DesignError(std::string("lmi_observer_gain: DSDP did not converge (stop reason ") +
                      std::to_string(static_cast<int>(reason)) + ": " + describe(reason) + ")");
  }
  DSDPSolutionType solution_type = DSDP_PDUNKNOWN;
  check_dsdp(DSDPGetSolutionType(dsdp, &solution_type), "DSDPGetSolutionType");
  if (solution_type != DSDP_PDFEASIBLE) {
    throw DesignError(std::string("lmi_observer_gain: DSDP solution type ") +
                      std::to_string(static_cast<int>(solution_type)) + ": " +
                      describe(solution_type));
  }
  double infeasibility = 0;
  check_dsdp(DSDPGetR(dsdp, &infeasibility), "DSDPGetR");
  if (infeasibility != 0.0) {
    throw DesignError("lmi_observer_gain: DSDP ended with infeasibility variable r = " +
                      format_number(infeasibility) +
                      " > 0 (LMI infeasible for this beta and gain_weight)");
  }

}

/// Independent verification of the returned point: P1 > 0 and the LMI < 0 at (P1, Y1).
void verify_solution(const AugmentedFaultModel& aug, const Matrix& FeT, const Matrix& De, double beta,
                     const Matrix& P1, const Matrix& Y1) {
  if (!P1.allFinite() || !Y1.allFinite()) {
    throw DesignError("lmi_observer_gain: DSDP returned non-finite P1 or Y1");
  }
  const Eigen::SelfAdjointEigenSolver<Matrix> p1_eig(P1, Eigen::EigenvaluesOnly);
  if (p1_eig.info() != Eigen::Success || !(p1_eig.eigenvalues().minCoeff() > 0)) {
    throw DesignError("lmi_observer_gain: P1 is not positive definite (min eigenvalue " +
                      format_number(p1_eig.eigenvalues().minCoeff()) + ")");
  }
  const Matrix lmi = lmi_linear_part(aug, FeT, De, P1, Y1) + lmi_constant_part(aug, beta);
  const Eigen::SelfAdjointEigenSolver<Matrix> lmi_eig(lmi, Eigen::EigenvaluesOnly);
  if (lmi_eig.info() != Eigen::Success || !(lmi_eig.eigenvalues().maxCoeff() < 0)) {
    throw DesignError("lmi_observer_gain: DSDP point violates the LMI (max eigenvalue " +
                      format_number(lmi_eig.eigenvalues().maxCoeff()) + ", must be < 0)");
  }

}

}  // namespace

Matrix lmi_observer_gain(const AugmentedFaultModel& aug, double beta, double eps_obs,
                         double gain_weight) {
  constexpr int n = kAugmentedStates;
  constexpr int p = kMeasurements;
  check_finite(beta, "beta");
  check_finite(eps_obs, "eps_obs");
  check_finite(gain_weight, "gain_weight");
  if (beta <= 0) throw std::invalid_argument("lmi_observer_gain: beta must be > 0");
  if (eps_obs <= 0) throw std::invalid_argument("lmi_observer_gain: eps_obs must be > 0 (the noise-free problem is ill-posed)");
  if (gain_weight <= 0) throw std::invalid_argument("lmi_observer_gain: gain_weight must be > 0");
  if (aug.Aef.rows() != n || aug.Aef.cols() != n || aug.Ce.rows() != p || aug.Ce.cols() != n ||
      aug.Fe.rows() != n || aug.Fe.cols() != kRoadInputs + kFaults || aug.Cef.rows() != kFaults ||
      aug.Cef.cols() != n) {
    throw std::invalid_argument("lmi_observer_gain: augmented model has wrong dimensions");
  }

  Matrix FeT = Matrix::Zero(n, kObserverInputs);
  FeT.leftCols(kRoadInputs + kFaults) = aug.Fe;
  Matrix De = Matrix::Zero(p, kObserverInputs);
  De.rightCols(kNoiseInputs) = eps_obs * Matrix::Identity(kNoiseInputs, kNoiseInputs);

  // Declared before the solver so that it is destroyed after DSDPDestroy.
  const std::vector<BlockData> data = build_sdp_data(aug, FeT, De, beta);

  DsdpSolver solver(kVariableCount);
  DSDP dsdp = solver.get();

  load_problem(dsdp, data, gain_weight);
  check_dsdp(DSDPSetup(dsdp), "DSDPSetup");
  check_dsdp(DSDPSolve(dsdp), "DSDPSolve");
  require_converged(dsdp);

  std::vector<double> y(kVariableCount);
  check_dsdp(DSDPGetY(dsdp, y.data(), kVariableCount), "DSDPGetY");
  const Matrix P1 = unpack_symmetric(y, 0, n);
  const Matrix Y1 = Eigen::Map<const Matrix>(y.data() + kY1Offset, n, p);
  verify_solution(aug, FeT, De, beta, P1, Y1);

  Matrix L = P1.llt().solve(Y1);
  if (!L.allFinite()) throw DesignError("lmi_observer_gain: L = P1^-1 Y1 is not finite");
  return L;
}

}  // namespace aftc
