// RAII owner of a SUNDIALS CVODE solver (SUNContext, N_Vectors, CVODE memory, nonlinear
// solver). Adams–Moulton with fixed-point iteration: the attitude problem is not stiff
// (nutation ≈ 220 s, orbit 1 day), so no Jacobian and no linear solver are needed.
//
// Every input discontinuity is an integration boundary: the caller passes the next edge
// as `tstop` (CVodeSetStopTime) so the solver never steps across it, and calls
// Reinitialize (CVodeReInit) after changing the inputs there.
#pragma once

#include <exception>
#include <string>
#include <vector>

namespace tiltops::sim {

class CvodeIntegrator {
 public:
  // Right-hand side ydot = f(t, y). It may throw: the exception is stored in the noexcept
  // CVODE callback and rethrown from IntegrateTo.
  using RhsFn = void (*)(double t, const double* y, double* ydot, void* user);

  CvodeIntegrator(int n, RhsFn rhs, void* user, double rtol, const std::vector<double>& atol,
                  long max_steps = 1'000'000);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  void Reinitialize(double t0, const double* y0);
  // Advances to tout (<= tstop) and writes the state there into y. Throws
  // std::runtime_error naming the CVODE failure.
  void IntegrateTo(double tout, double tstop, double* y);

  double time() const { return t_; }
  // How far the solver has actually stepped (>= time(): it may step past an output time).
  double internal_time() const;
  long num_steps() const;
  long num_rhs_evals() const;
  long num_reinits() const { return reinits_; }
  long num_error_test_failures() const;
  long num_nonlinear_failures() const;

 private:
  static int RhsCallback(double t, void* y, void* ydot, void* self) noexcept;

  int n_;
  RhsFn rhs_;
  void* user_;
  void* ctx_ = nullptr;   // SUNContext
  void* y_ = nullptr;     // N_Vector
  void* atol_ = nullptr;  // N_Vector
  void* mem_ = nullptr;   // CVODE memory
  void* nls_ = nullptr;   // SUNNonlinearSolver
  double t_ = 0.0;
  double tstop_set_ = 0.0;
  bool have_tstop_ = false;
  long reinits_ = 0;
  long steps_total_ = 0, rhs_total_ = 0, etf_total_ = 0, ncf_total_ = 0;
  std::exception_ptr pending_;
};

}  // namespace tiltops::sim
