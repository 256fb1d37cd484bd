#include "aftc/runtime/ode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstring>
#include <vector>
#include <stdexcept>
#include <string>

namespace aftc {

const char* cvode_failure_text(int flag) noexcept {
  switch (flag) {
    case CV_TOO_MUCH_WORK: return "CV_TOO_MUCH_WORK: over plant.max_steps";
    case CV_TOO_MUCH_ACC: return "CV_TOO_MUCH_ACC: tolerances too tight";
    case CV_ERR_FAILURE: return "CV_ERR_FAILURE: error test failed";
    case CV_CONV_FAILURE: return "CV_CONV_FAILURE: Newton failed";
    case CV_LSETUP_FAIL: return "CV_LSETUP_FAIL: linear setup failed";
    case CV_LSOLVE_FAIL: return "CV_LSOLVE_FAIL: linear solve failed";
    case CV_RHSFUNC_FAIL: return "CV_RHSFUNC_FAIL: right-hand side failed";
    case CV_REPTD_RHSFUNC_ERR: return "CV_REPTD_RHSFUNC_ERR: right-hand side";
    case CV_TOO_CLOSE: return "CV_TOO_CLOSE: interval too short";
    case CV_ILL_INPUT: return "CV_ILL_INPUT: invalid input";
    default: return "CVODE failed";
  }
}


struct OdeIntegrator::Impl {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  std::vector<double> last_good;  ///< the state at t_ (restored when CVODE fails)
  SUNMatrix J = nullptr;
  SUNLinearSolver LS = nullptr;
  void* cvode = nullptr;
  Rhs rhs = nullptr;
  Jac jac = nullptr;
  void* user = nullptr;
  int n = 0;

  ~Impl() {
    if (cvode) CVodeFree(&cvode);
    if (LS) SUNLinSolFree(LS);
    if (J) SUNMatDestroy(J);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  // C callbacks registered with CVODE: noexcept (the user functions are noexcept too).
  static int f(realtype t, N_Vector y, N_Vector ydot, void* self) noexcept {
    auto* impl = static_cast<Impl*>(self);
    return impl->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), impl->user);
  }
  static int jacobian(realtype t, N_Vector y, N_Vector, SUNMatrix Jm, void* self, N_Vector, N_Vector,
                      N_Vector) noexcept {
    auto* impl = static_cast<Impl*>(self);
    // SUNDenseMatrix data is column-major n x n.
    return impl->jac(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(Jm), impl->user);
  }
};

namespace {
void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE setup failed in ") + what + " (flag " + std::to_string(flag) + ")");
}
}  // namespace

OdeIntegrator::OdeIntegrator(int n, Rhs rhs, Jac jac, void* user, const OdeTolerances& tol)
    : impl_(std::make_unique<Impl>()), n_(n) {
  if (n <= 0 || rhs == nullptr) throw std::invalid_argument("OdeIntegrator: need n > 0 and a right-hand side");
  if (!(tol.relative > 0) || !(tol.absolute > 0)) {
    throw std::invalid_argument("OdeIntegrator: tolerances must be > 0");
  }
  Impl& m = *impl_;
  m.rhs = rhs;
  m.jac = jac;
  m.user = user;
  m.n = n;
  check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = N_VNew_Serial(n, m.ctx);
  if (!m.y) throw std::runtime_error("CVODE: N_VNew_Serial failed");
  m.last_good.assign(static_cast<std::size_t>(n), 0.0);
  N_VConst(0.0, m.y);
  m.cvode = CVodeCreate(CV_BDF, m.ctx);
  if (!m.cvode) throw std::runtime_error("CVODE: CVodeCreate failed");
  check(CVodeInit(m.cvode, &Impl::f, 0.0, m.y), "CVodeInit");
  check(CVodeSetUserData(m.cvode, &m), "CVodeSetUserData");
  check(CVodeSStolerances(m.cvode, tol.relative, tol.absolute), "CVodeSStolerances");
  check(CVodeSetMaxNumSteps(m.cvode, tol.max_steps_per_call), "CVodeSetMaxNumSteps");
  m.J = SUNDenseMatrix(n, n, m.ctx);
  m.LS = SUNLinSol_Dense(m.y, m.J, m.ctx);
  if (!m.J || !m.LS) throw std::runtime_error("CVODE: dense linear solver creation failed");
  check(CVodeSetLinearSolver(m.cvode, m.LS, m.J), "CVodeSetLinearSolver");
  if (jac) check(CVodeSetJacFn(m.cvode, &Impl::jacobian), "CVodeSetJacFn");
}

OdeIntegrator::~OdeIntegrator() = default;

int OdeIntegrator::reset(double t0, const double* x0) noexcept {
  std::memcpy(N_VGetArrayPointer(impl_->y), x0, sizeof(double) * n_);
  t_ = t0;
  return CVodeReInit(impl_->cvode, t0, impl_->y);
}

int OdeIntegrator::advance(double t1, double* x) noexcept {
  if (t1 <= t_) {
    std::memcpy(x, N_VGetArrayPointer(impl_->y), sizeof(double) * n_);
    return 0;
  }
  int flag = CVodeSetStopTime(impl_->cvode, t1);
  if (flag < 0) return flag;
  realtype t_reached = t_;
  double* y = N_VGetArrayPointer(impl_->y);
  std::memcpy(impl_->last_good.data(), y, sizeof(double) * n_);
  flag = CVode(impl_->cvode, t1, impl_->y, &t_reached, CV_NORMAL);
  if (flag < 0) {
    // CVODE leaves y at its last internal step; the state stays the one at the last good time.
    std::memcpy(y, impl_->last_good.data(), sizeof(double) * n_);
    return flag;
  }
  t_ = t_reached;
  std::memcpy(x, N_VGetArrayPointer(impl_->y), sizeof(double) * n_);
  return 0;
}

long OdeIntegrator::total_steps() const noexcept {
  long steps = 0;
  CVodeGetNumSteps(impl_->cvode, &steps);
  return steps;
}

}  // namespace aftc
