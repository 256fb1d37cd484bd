// Observer gain from Theorem 1's LMI (DSDP), checked independently of the SDP solver.
//
// lmi_observer_gain returns only L, so the test builds its own certificate P for Theorem 1: for a
// stable error system (A, B, C) = (Aef - L Ce, Fe~ - L De, Cef), the stabilising solution of the
// Riccati equation  A'P + PA + PBB'P/beta^2 + C'C + eps I = 0  (stable invariant subspace of the
// Hamiltonian) makes, by the Schur complement, the LMI
//   [[A'P + PA, PB, C'], [B'P, -beta^2 I, 0], [C, 0, -I]]
// negative definite; i.e. Theorem 1 holds with P1 = P, Y1 = P L.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "aftc/model/halfcar_model.hpp"
#include "aftc/design/observer_synthesis.hpp"

using namespace aftc;

namespace {

constexpr double kBeta = 0.8;
constexpr double kEpsObs = 2e-4;
constexpr int kObserverNoiseInputs = kMeasurements;
constexpr int kObserverDisturbances = kRoadInputs + kFaults + kObserverNoiseInputs;  // w~

AugmentedFaultModel paper_augmented_model() {
  return build_augmented_fault_model(build_halfcar_model(VehicleParams{}),
                                     50.0 * Matrix::Identity(kFaults, kFaults));
}

struct ObserverErrorMatrices {
  Matrix A, B, C;
};

ObserverErrorMatrices lmi_test_error_system(const AugmentedFaultModel& aug, const Matrix& L) {
  Matrix FeT = Matrix::Zero(kAugmentedStates, kObserverDisturbances);
  FeT.leftCols(kRoadInputs + kFaults) = aug.Fe;
  Matrix De = Matrix::Zero(kMeasurements, kObserverDisturbances);
  De.rightCols(kObserverNoiseInputs) = kEpsObs * Matrix::Identity(kMeasurements, kMeasurements);
  return {aug.Aef - L * aug.Ce, FeT - L * De, aug.Cef};
}

/// Stabilising solution of A'P + PA + P R P + Q = 0 from the stable invariant subspace of the
/// Hamiltonian [[A, R], [-Q, -A']] (eigenvector basis; the eigenvalues here are distinct).
Matrix stabilising_riccati_solution(const Matrix& A, const Matrix& R, const Matrix& Q) {
  const Eigen::Index n = A.rows();
  Matrix H(2 * n, 2 * n);
  H << A, R, -Q, -A.transpose();
  const Eigen::ComplexEigenSolver<Matrix> eig(H);
  Eigen::MatrixXcd basis(2 * n, n);
  Eigen::Index found = 0;
  for (Eigen::Index k = 0; k < 2 * n; ++k) {
    if (eig.eigenvalues()(k).real() < 0 && found < n)
      basis.col(found++) = eig.eigenvectors().col(k);
  }
  if (found != n) return Matrix();
  const Eigen::MatrixXcd X1 = basis.topRows(n);
  const Eigen::MatrixXcd X2 = basis.bottomRows(n);
  // P = X2 X1^-1, i.e. P' = X1'^-1 X2'.
  const Matrix P = X1.transpose().partialPivLu().solve(X2.transpose()).transpose().real();
  return 0.5 * (P + P.transpose());
}

}  // namespace

TEST(ObserverLmi, PaperModelGainSatisfiesTheorem1) {
  const AugmentedFaultModel aug = paper_augmented_model();
  const Matrix L = lmi_observer_gain(aug, kBeta, kEpsObs, 1.0);
  ASSERT_EQ(L.rows(), kAugmentedStates);
  ASSERT_EQ(L.cols(), kMeasurements);
  ASSERT_TRUE(L.allFinite());

  const ObserverErrorMatrices e = lmi_test_error_system(aug, L);
  EXPECT_LT(spectral_abscissa(e.A), 0.0);

  // Certificate P for Theorem 1 (see the file comment), independent of DSDP. The margin eps is
  // limited by the ill-scaled states (no stabilising solution from ~1e-4 up) and must stay well
  // above the Riccati residual (~5e-7 here).
  const double eps = 1e-5;
  const Matrix P = stabilising_riccati_solution(
      e.A, e.B * e.B.transpose() / (kBeta * kBeta),
      e.C.transpose() * e.C + eps * Matrix::Identity(kAugmentedStates, kAugmentedStates));
  ASSERT_EQ(P.rows(), kAugmentedStates) << "Hamiltonian has eigenvalues on the imaginary axis";
  const Eigen::SelfAdjointEigenSolver<Matrix> p_eig(P, Eigen::EigenvaluesOnly);
  EXPECT_GT(p_eig.eigenvalues().minCoeff(), 0.0);

  const int n = kAugmentedStates;
  const int q = kObserverDisturbances;
  Matrix lmi = Matrix::Zero(n + q + kFaults, n + q + kFaults);
  lmi.topLeftCorner(n, n) = e.A.transpose() * P + P * e.A;
  lmi.block(0, n, n, q) = P * e.B;
  lmi.block(n, 0, q, n) = (P * e.B).transpose();
  lmi.block(0, n + q, n, kFaults) = e.C.transpose();
  lmi.block(n + q, 0, kFaults, n) = e.C;
  lmi.block(n, n, q, q) = -kBeta * kBeta * Matrix::Identity(q, q);
  lmi.bottomRightCorner(kFaults, kFaults) = -Matrix::Identity(kFaults, kFaults);
  // The LMI's eigenvalues near zero are tiny in absolute terms (the data spans ~1e-8..1e4), so the
  // well-conditioned Schur complement is checked as well: LMI < 0 <=> it is < 0 (given -beta^2 I,
  // -I < 0), and by construction it equals -eps I up to the Riccati residual.
  const Eigen::SelfAdjointEigenSolver<Matrix> lmi_eig(lmi, Eigen::EigenvaluesOnly);
  EXPECT_LT(lmi_eig.eigenvalues().maxCoeff(), 0.0);
  const Matrix PB = P * e.B;
  const Matrix schur_complement =
      e.A.transpose() * P + P * e.A + PB * PB.transpose() / (kBeta * kBeta) + e.C.transpose() * e.C;
  const Eigen::SelfAdjointEigenSolver<Matrix> schur_eig(schur_complement, Eigen::EigenvaluesOnly);
  EXPECT_LT(schur_eig.eigenvalues().maxCoeff(), -0.5 * eps);
}

TEST(ObserverLmi, RejectsInvalidArguments) {
  const AugmentedFaultModel aug = paper_augmented_model();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(lmi_observer_gain(aug, 0.0, kEpsObs, 1.0), std::invalid_argument);
  EXPECT_THROW(lmi_observer_gain(aug, -0.8, kEpsObs, 1.0), std::invalid_argument);
  EXPECT_THROW(lmi_observer_gain(aug, nan, kEpsObs, 1.0), std::invalid_argument);
  EXPECT_THROW(lmi_observer_gain(aug, kBeta, -1e-4, 1.0), std::invalid_argument);
  EXPECT_THROW(lmi_observer_gain(aug, kBeta, 0.0, 1.0), std::invalid_argument);  // as the config: > 0
  EXPECT_THROW(lmi_observer_gain(aug, kBeta, kEpsObs, 0.0), std::invalid_argument);
  EXPECT_THROW(lmi_observer_gain(aug, kBeta, kEpsObs, -1.0), std::invalid_argument);
  EXPECT_THROW(lmi_observer_gain(aug, kBeta, kEpsObs, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
}
