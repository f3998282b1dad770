#include "sim/integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <stdexcept>

namespace tiltops::sim {
namespace {

// The SUNDIALS examples' check_flag, as an exception: every return code is checked where
// the call is made.
void Check(int flag, const char* call) {
  if (flag < 0) {
    throw std::runtime_error(std::string("CVODE: ") + call + " failed: " +
                             CVodeGetReturnFlagName(flag));
  }
}
template <typename P>
P* CheckPtr(P* p, const char* call) {
  if (p == nullptr) throw std::runtime_error(std::string("CVODE: ") + call + " returned NULL");
  return p;
}

N_Vector V(void* p) { return static_cast<N_Vector>(p); }

constexpr double kInitialStep_s = 0.1;

}  // namespace

int CvodeIntegrator::RhsCallback(double t, void* y, void* ydot, void* self) noexcept {
  auto* me = static_cast<CvodeIntegrator*>(self);
  try {
    me->rhs_(t, N_VGetArrayPointer(V(y)), N_VGetArrayPointer(V(ydot)), me->user_);
    return 0;
  } catch (...) {
    me->pending_ = std::current_exception();
    return -1;  // unrecoverable: CVode returns CV_RHSFUNC_FAIL and we rethrow
  }
}

CvodeIntegrator::CvodeIntegrator(int n, RhsFn rhs, void* user, double rtol,
                                 const std::vector<double>& atol, long max_steps)
    : n_(n), rhs_(rhs), user_(user) {
  if (static_cast<int>(atol.size()) != n) throw std::invalid_argument("CVODE: atol size != n");
  SUNContext ctx = nullptr;
  Check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  ctx_ = ctx;
  y_ = CheckPtr(N_VNew_Serial(n, ctx), "N_VNew_Serial");
  atol_ = CheckPtr(N_VNew_Serial(n, ctx), "N_VNew_Serial");
  for (int k = 0; k < n; ++k) {
    N_VGetArrayPointer(V(y_))[k] = 0.0;
    N_VGetArrayPointer(V(atol_))[k] = atol[k];
  }
  mem_ = CheckPtr(CVodeCreate(CV_ADAMS, ctx), "CVodeCreate");
  auto f = [](sunrealtype t, N_Vector y, N_Vector ydot, void* self) -> int {
    return RhsCallback(t, y, ydot, self);
  };
  Check(CVodeInit(mem_, f, 0.0, V(y_)), "CVodeInit");
  Check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
  Check(CVodeSVtolerances(mem_, rtol, V(atol_)), "CVodeSVtolerances");
  nls_ = CheckPtr(SUNNonlinSol_FixedPoint(V(y_), 0, ctx), "SUNNonlinSol_FixedPoint");
  Check(CVodeSetNonlinearSolver(mem_, static_cast<SUNNonlinearSolver>(nls_)),
        "CVodeSetNonlinearSolver");
  Check(CVodeSetMaxNumSteps(mem_, max_steps), "CVodeSetMaxNumSteps");
  // Steps longer than a tenth of the nutation period buy nothing and risk aliasing it.
  Check(CVodeSetMaxStep(mem_, 20.0), "CVodeSetMaxStep");
}

CvodeIntegrator::~CvodeIntegrator() {
  if (mem_ != nullptr) CVodeFree(&mem_);
  if (nls_ != nullptr) SUNNonlinSolFree(static_cast<SUNNonlinearSolver>(nls_));
  if (y_ != nullptr) N_VDestroy(V(y_));
  if (atol_ != nullptr) N_VDestroy(V(atol_));
  if (ctx_ != nullptr) {
    SUNContext ctx = static_cast<SUNContext>(ctx_);
    SUNContext_Free(&ctx);
  }
}

void CvodeIntegrator::Reinitialize(double t0, const double* y0) {
  double* y = N_VGetArrayPointer(V(y_));
  for (int k = 0; k < n_; ++k) y[k] = y0[k];
  // CVodeReInit zeroes the counters: keep the totals.
  long n = 0;
  CVodeGetNumSteps(mem_, &n);
  steps_total_ += n;
  CVodeGetNumRhsEvals(mem_, &n);
  rhs_total_ += n;
  CVodeGetNumErrTestFails(mem_, &n);
  etf_total_ += n;
  CVodeGetNumNonlinSolvConvFails(mem_, &n);
  ncf_total_ += n;
  Check(CVodeReInit(mem_, t0, V(y_)), "CVodeReInit");
  // A fixed first step: CVODE would otherwise estimate it from the first output time, and
  // the numbers would depend on how the caller happens to step the clock (a console frame
  // vs a headless hour). Determinism of replays rests on this.
  Check(CVodeSetInitStep(mem_, kInitialStep_s), "CVodeSetInitStep");
  t_ = t0;
  have_tstop_ = false;
  ++reinits_;
}

void CvodeIntegrator::IntegrateTo(double tout, double tstop, double* y) {
  if (tout <= t_) {
    const double* cur = N_VGetArrayPointer(V(y_));
    if (tout == t_) {
      for (int k = 0; k < n_; ++k) y[k] = cur[k];
      return;
    }
    throw std::logic_error("CVODE: IntegrateTo backwards in time");
  }
  if (!have_tstop_ || tstop != tstop_set_) {
    Check(CVodeSetStopTime(mem_, tstop), "CVodeSetStopTime");
    tstop_set_ = tstop;
    have_tstop_ = true;
  }
  double t_reached = t_;
  const int flag = CVode(mem_, tout, V(y_), &t_reached, CV_NORMAL);
  if (pending_) {
    std::exception_ptr e = pending_;
    pending_ = nullptr;
    std::rethrow_exception(e);
  }
  Check(flag, "CVode");
  // Newer SUNDIALS disable the stop time once reached; set it again on the next call.
  if (flag == CV_TSTOP_RETURN) have_tstop_ = false;
  t_ = t_reached;
  const double* cur = N_VGetArrayPointer(V(y_));
  for (int k = 0; k < n_; ++k) y[k] = cur[k];
}

double CvodeIntegrator::internal_time() const {
  double tn = t_;
  if (CVodeGetCurrentTime(mem_, &tn) < 0) return t_;
  return tn;
}

long CvodeIntegrator::num_steps() const {
  long n = 0;
  CVodeGetNumSteps(mem_, &n);
  return steps_total_ + n;
}

long CvodeIntegrator::num_rhs_evals() const {
  long n = 0;
  CVodeGetNumRhsEvals(mem_, &n);
  return rhs_total_ + n;
}

}  // namespace tiltops::sim

namespace tiltops::sim {

long CvodeIntegrator::num_error_test_failures() const {
  long n = 0;
  CVodeGetNumErrTestFails(mem_, &n);
  return etf_total_ + n;
}

long CvodeIntegrator::num_nonlinear_failures() const {
  long n = 0;
  CVodeGetNumNonlinSolvConvFails(mem_, &n);
  return ncf_total_ + n;
}

}  // namespace tiltops::sim
