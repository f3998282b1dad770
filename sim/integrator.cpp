#include "sim/integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <stdexcept>

#include "sim/serial_vector_ops.hpp"
#include "util/demand.hpp"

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

void CvodeIntegrator::ContextDeleter::operator()(void* p) const noexcept {
  SUNContext ctx = static_cast<SUNContext>(p);
  SUNContext_Free(&ctx);
}
void CvodeIntegrator::VectorDeleter::operator()(void* p) const noexcept { N_VDestroy(V(p)); }
void CvodeIntegrator::SolverDeleter::operator()(void* p) const noexcept {
  SUNNonlinSolFree(static_cast<SUNNonlinearSolver>(p));
}
void CvodeIntegrator::CvodeDeleter::operator()(void* p) const noexcept { CVodeFree(&p); }

CvodeIntegrator::CvodeIntegrator(int n, RhsFn rhs, void* user, double rtol,
                                 const std::vector<double>& atol, long max_steps)
    : n_(n), rhs_(rhs), user_(user) {
  if (static_cast<int>(atol.size()) != n) throw std::invalid_argument("CVODE: atol size != n");
  SUNContext ctx = nullptr;
  Check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  ctx_.reset(ctx);
  y_.reset(CheckPtr(N_VNew_Serial(n, ctx), "N_VNew_Serial"));
  atol_.reset(CheckPtr(N_VNew_Serial(n, ctx), "N_VNew_Serial"));
  // Before CVODE clones them: its working vectors inherit the compiled operations.
  UseCompiledSerialOps(V(y_.get()));
  UseCompiledSerialOps(V(atol_.get()));
  for (int k = 0; k < n; ++k) {
    N_VGetArrayPointer(V(y_.get()))[k] = 0.0;
    N_VGetArrayPointer(V(atol_.get()))[k] = atol[static_cast<size_t>(k)];
  }
  nls_.reset(CheckPtr(SUNNonlinSol_FixedPoint(V(y_.get()), 0, ctx), "SUNNonlinSol_FixedPoint"));
  mem_.reset(CheckPtr(CVodeCreate(CV_ADAMS, ctx), "CVodeCreate"));
  void* mem = mem_.get();
  auto f = [](sunrealtype t, N_Vector y, N_Vector ydot, void* self) -> int {
    return RhsCallback(t, y, ydot, self);
  };
  Check(CVodeInit(mem, f, 0.0, V(y_.get())), "CVodeInit");
  Check(CVodeSetUserData(mem, this), "CVodeSetUserData");
  Check(CVodeSVtolerances(mem, rtol, V(atol_.get())), "CVodeSVtolerances");
  Check(CVodeSetNonlinearSolver(mem, static_cast<SUNNonlinearSolver>(nls_.get())), "CVodeSetNonlinearSolver");
  Check(CVodeSetMaxNumSteps(mem, max_steps), "CVodeSetMaxNumSteps");
  // Steps longer than a tenth of the nutation period buy nothing and risk aliasing it.
  Check(CVodeSetMaxStep(mem, 20.0), "CVodeSetMaxStep");
}

CvodeIntegrator::~CvodeIntegrator() = default;

long CvodeIntegrator::Counter(int (*get)(void*, long*), const char* name) const {
  long n = 0;
  const int flag = get(mem_.get(), &n);
  TILTOPS_DEMAND_MSG(flag == CV_SUCCESS, name);  // only fails without CVODE memory
  return n;
}

double CvodeIntegrator::last_step() const {
  double h = 0.0;
  if (CVodeGetLastStep(mem_.get(), &h) < 0) return 0.0;
  return h;
}

void CvodeIntegrator::Reinitialize(double t0, const double* y0, double h0) {
  double* y = N_VGetArrayPointer(V(y_.get()));
  for (int k = 0; k < n_; ++k) y[k] = y0[k];
  // CVodeReInit zeroes the counters: keep the totals.
  steps_total_ += Counter(CVodeGetNumSteps, "CVodeGetNumSteps");
  rhs_total_ += Counter(CVodeGetNumRhsEvals, "CVodeGetNumRhsEvals");
  etf_total_ += Counter(CVodeGetNumErrTestFails, "CVodeGetNumErrTestFails");
  ncf_total_ += Counter(CVodeGetNumNonlinSolvConvFails, "CVodeGetNumNonlinSolvConvFails");
  Check(CVodeReInit(mem_.get(), t0, V(y_.get())), "CVodeReInit");
  // A fixed first step: CVODE would otherwise estimate it from the first output time, and
  // the numbers would depend on how the caller happens to step the clock (a console frame
  // vs a headless hour). Determinism of replays rests on this.
  Check(CVodeSetInitStep(mem_.get(), h0 > 0.0 ? h0 : kInitialStep_s), "CVodeSetInitStep");
  t_ = t0;
  have_tstop_ = false;
  ++reinits_;
}

void CvodeIntegrator::IntegrateTo(double tout, double tstop, double* y) {
  if (tout <= t_) {
    const double* cur = N_VGetArrayPointer(V(y_.get()));
    if (tout == t_) {
      for (int k = 0; k < n_; ++k) y[k] = cur[k];
      return;
    }
    TILTOPS_DEMAND_MSG(false, "CVODE: IntegrateTo backwards in time");
  }
  if (!have_tstop_ || tstop != tstop_set_) {
    Check(CVodeSetStopTime(mem_.get(), tstop), "CVodeSetStopTime");
    tstop_set_ = tstop;
    have_tstop_ = true;
  }
  double t_reached = t_;
  const int flag = CVode(mem_.get(), tout, V(y_.get()), &t_reached, CV_NORMAL);
  if (pending_) {
    std::exception_ptr e = pending_;
    pending_ = nullptr;
    std::rethrow_exception(e);
  }
  Check(flag, "CVode");
  // Newer SUNDIALS disable the stop time once reached; set it again on the next call.
  if (flag == CV_TSTOP_RETURN) have_tstop_ = false;
  t_ = t_reached;
  const double* cur = N_VGetArrayPointer(V(y_.get()));
  for (int k = 0; k < n_; ++k) y[k] = cur[k];
}

double CvodeIntegrator::internal_time() const {
  double tn = t_;
  if (CVodeGetCurrentTime(mem_.get(), &tn) < 0) return t_;
  return tn;
}

long CvodeIntegrator::num_steps() const { return steps_total_ + Counter(CVodeGetNumSteps, "CVodeGetNumSteps"); }
long CvodeIntegrator::num_rhs_evals() const {
  return rhs_total_ + Counter(CVodeGetNumRhsEvals, "CVodeGetNumRhsEvals");
}
long CvodeIntegrator::num_error_test_failures() const {
  return etf_total_ + Counter(CVodeGetNumErrTestFails, "CVodeGetNumErrTestFails");
}
long CvodeIntegrator::num_nonlinear_failures() const {
  return ncf_total_ + Counter(CVodeGetNumNonlinSolvConvFails, "CVodeGetNumNonlinSolvConvFails");
}

}  // namespace tiltops::sim
