// A thin RAII wrapper around SUNDIALS CVODE (BDF, dense direct linear solver) for
//   x' = f(t, x)
// with a user right-hand side and an optional dense Jacobian. Memory is allocated once at
// construction; advance() does not allocate.
#pragma once

#include <memory>

namespace aftc {

struct OdeTolerances {
  // Defaults: the run's RMS indicators agree with rtol 1e-10 runs to ~1e-4 relative, at about
  // half the cost (bench/RESULTS.md); scenarios can tighten them (plant.rtol / plant.atol).
  double relative = 1e-6;
  double absolute = 1e-9;
  long max_steps_per_call = 100000;
};

/// What a CVODE return flag means, as a short static string (no allocation; for Status reasons
/// and the health's detail, at most 40 characters).
const char* cvode_failure_text(int flag) noexcept;

class OdeIntegrator {
 public:
  /// f(t, x, dxdt, user) and jac(t, x, J column-major n*n, user) return 0 on success, > 0 for a
  /// recoverable and < 0 for an unrecoverable error (CVODE's convention). jac may be null (CVODE
  /// then uses difference quotients).
  using Rhs = int (*)(double t, const double* x, double* dxdt, void* user) noexcept;
  using Jac = int (*)(double t, const double* x, double* jacobian, void* user) noexcept;

  /// Throws std::runtime_error if CVODE cannot be set up.
  OdeIntegrator(int n, Rhs rhs, Jac jac, void* user, const OdeTolerances& tol);
  ~OdeIntegrator();
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  /// Restarts the integration at (t0, x0): use after any discontinuity of f.
  int reset(double t0, const double* x0) noexcept;

  /// Integrates from the current time to t1 exactly (stop time t1) and copies x(t1) into x.
  /// Returns 0 on success, CVODE's negative flag on failure.
  int advance(double t1, double* x) noexcept;

  double time() const noexcept { return t_; }
  int size() const noexcept { return n_; }
  long total_steps() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int n_ = 0;
  double t_ = 0;
};

}  // namespace aftc
