#include "aftc/design/hinf_norm.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <vector>

#include "aftc/config/config_error.hpp"
#include "slicot.hpp"

namespace aftc {

HinfNorm hinf_norm_ab13dd(const StateSpace& sys, double tolerance) {
  sys.check_dimensions("hinf_norm_ab13dd");
  const int n = static_cast<int>(sys.states());
  const int m = static_cast<int>(sys.inputs());
  const int p = static_cast<int>(sys.outputs());
  if (m == 0 || p == 0) return {};
  Matrix A = sys.A, B = sys.B, C = sys.C, D = sys.D;  // column-major copies
  const int lda = std::max(1, n), ldb = std::max(1, n), ldc = std::max(1, p), ldd = std::max(1, p);
  const int lde = 1;
  double E_unused = 0;
  const int minpm = std::min(p, m), maxpm = std::max(p, m);
  // Documented easily computable upper bound, doubled (NOTES.md: give it twice the bounds).
  const int ldwork = 2 * std::max(1, 15 * n * n + p * p + m * m + (6 * n + 3) * (p + m) + 4 * p * m +
                                          n * m + 22 * n + 7 * minpm);
  const int lcwork = 2 * std::max(1, (n + m) * (n + p) + 2 * minpm + maxpm);
  std::vector<int> iwork(std::max(1, n));
  std::vector<double> dwork(ldwork);
  std::vector<std::complex<double>> cwork(lcwork);
  double fpeak[2] = {0.0, 1.0};
  double gpeak[2] = {0.0, 0.0};
  int info = -999;
  ab13dd_("C", "I", "S", "D", &n, &m, &p, fpeak, A.data(), &lda, &E_unused, &lde, B.data(), &ldb,
          C.data(), &ldc, D.data(), &ldd, gpeak, &tolerance, iwork.data(), dwork.data(), &ldwork,
          cwork.data(), &lcwork, &info, 1, 1, 1, 1);
  if (info != 0) throw DesignError("SLICOT AB13DD failed with INFO = " + std::to_string(info));
  HinfNorm r;
  r.norm = gpeak[1] == 0.0 ? std::numeric_limits<double>::infinity() : gpeak[0];
  r.peak_frequency_rad_s = fpeak[1] == 0.0 ? std::numeric_limits<double>::infinity() : fpeak[0];
  return r;
}

namespace {
double sigma_max(const StateSpace& sys, double w) {
  const Eigen::MatrixXcd G = sys.frequency_response(w);
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(G);
  return svd.singularValues().size() ? svd.singularValues()(0) : 0.0;
}
}  // namespace

HinfNorm hinf_norm_sweep(const StateSpace& sys, double w_min, double w_max, int points_per_decade) {
  sys.check_dimensions("hinf_norm_sweep");
  const double lmin = std::log10(w_min), lmax = std::log10(w_max);
  const int n = std::max(2, static_cast<int>(std::ceil((lmax - lmin) * points_per_decade)) + 1);
  std::vector<double> logw(n), gain(n);
  int best = 0;
  for (int i = 0; i < n; ++i) {
    logw[i] = lmin + (lmax - lmin) * i / (n - 1);
    gain[i] = sigma_max(sys, std::pow(10.0, logw[i]));
    if (gain[i] > gain[best]) best = i;
  }
  // Golden-section refinement on log(w) between the neighbours of the best grid point.
  double lo = logw[std::max(0, best - 1)], hi = logw[std::min(n - 1, best + 1)];
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double f1 = sigma_max(sys, std::pow(10.0, x1)), f2 = sigma_max(sys, std::pow(10.0, x2));
  for (int it = 0; it < 80 && hi - lo > 1e-13; ++it) {
    if (f1 > f2) {
      hi = x2; x2 = x1; f2 = f1; x1 = hi - phi * (hi - lo); f1 = sigma_max(sys, std::pow(10.0, x1));
    } else {
      lo = x1; x1 = x2; f1 = f2; x2 = lo + phi * (hi - lo); f2 = sigma_max(sys, std::pow(10.0, x2));
    }
  }
  HinfNorm r;
  r.norm = gain[best];
  r.peak_frequency_rad_s = std::pow(10.0, logw[best]);
  const double fm = std::max(f1, f2);
  if (fm > r.norm) {
    r.norm = fm;
    r.peak_frequency_rad_s = std::pow(10.0, f1 > f2 ? x1 : x2);
  }
  // High-frequency limit sigma_max(D).
  if (sys.D.size()) {
    Eigen::JacobiSVD<Matrix> svd(sys.D);
    if (svd.singularValues()(0) > r.norm) {
      r.norm = svd.singularValues()(0);
      r.peak_frequency_rad_s = std::numeric_limits<double>::infinity();
    }
  }
  return r;
}

}  // namespace aftc
