#include "core/sim/cvode_integrator.hpp"


#include <cstdlib>
#include <stdexcept>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

namespace stepsynth {

struct CvodeIntegrator::Impl {
  SUNContext context = nullptr;
  void* memory = nullptr;
  N_Vector y = nullptr;
  N_Vector scratch = nullptr;
  SUNNonlinearSolver nonlinear = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear = nullptr;
  OdeSystem* system = nullptr;
  int n = 0, guards = 0;
  bool initialised = false;
  CvodeOptions options;
  SolverStats totals;   // counters of finished restarts
  std::string last_message;
  std::string last_function;  // the CVODE function that reported the last error
  // The last state handed out (restart point of RestartAtCloseRoots) and the
  // settings a CVodeReInit there must keep.
  double last_t = 0.0;
  std::vector<double> last_y;
  std::vector<int> directions;  // CVODE's form of the guard directions (SetGuardDirections)
  double t_stop = 0.0;
  bool has_stop = false;
  long close_root_restarts = 0;

  static int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    return self->system->Rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  }
  static int Guards(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
    auto* self = static_cast<Impl*>(user);
    return self->system->Guards(t, N_VGetArrayPointer(y), g);
  }
  static void ErrorHandler(int, const char* module, const char* function, char* msg, void* user) {
    auto* self = static_cast<Impl*>(user);
    self->last_message = std::string(module) + "/" + function + ": " + msg;
    self->last_function = function;
  }
  SolverStats Current() const {
    SolverStats s;
    if (!initialised) return s;
    long v = 0;
    CVodeGetNumSteps(memory, &v), s.steps = v;
    CVodeGetNumRhsEvals(memory, &v), s.rhs_evals = v;
    if (linear) CVodeGetNumLinRhsEvals(memory, &v), s.rhs_evals += v;
    CVodeGetNumGEvals(memory, &v), s.root_evals = v;
    CVodeGetNumErrTestFails(memory, &v), s.error_test_failures = v;
    CVodeGetNumNonlinSolvConvFails(memory, &v), s.nonlinear_failures = v;
    return s;
  }
};

namespace {
void Check(int flag, const char* what) {
  if (flag < 0) {
    char* name = CVodeGetReturnFlagName(flag);
    std::string message = std::string(what) + " failed: " + (name ? name : "?");
    std::free(name);
    throw std::runtime_error(message);
  }
}
}  // namespace

CvodeIntegrator::CvodeIntegrator(int state_size, int guard_count, OdeSystem* system,
                                 const CvodeOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.system = system;
  s.n = state_size;
  s.guards = guard_count;
  s.options = options;
  if (SUNContext_Create(nullptr, &s.context) != 0) throw std::runtime_error("SUNContext_Create failed");
  s.y = N_VNew_Serial(state_size, s.context);
  s.scratch = N_VNew_Serial(state_size, s.context);
  s.memory = CVodeCreate(options.method == CvodeMethod::kAdams ? CV_ADAMS : CV_BDF, s.context);
  if (!s.y || !s.scratch || !s.memory) throw std::runtime_error("CVODE allocation failed");
  // Fused vector operations: fewer calls per step on the small state (CVODE
  // clones its work vectors from y, so they inherit the setting).
  N_VEnableFusedOps_Serial(s.y, SUNTRUE);
}

CvodeIntegrator::~CvodeIntegrator() {
  Impl& s = *impl_;
  if (s.memory) CVodeFree(&s.memory);
  if (s.linear) SUNLinSolFree(s.linear);
  if (s.matrix) SUNMatDestroy(s.matrix);
  if (s.nonlinear) SUNNonlinSolFree(s.nonlinear);
  if (s.y) N_VDestroy(s.y);
  if (s.scratch) N_VDestroy(s.scratch);
  if (s.context) SUNContext_Free(&s.context);
}

void CvodeIntegrator::Restart(double t, const double* y) {
  Impl& s = *impl_;
  double* data = N_VGetArrayPointer(s.y);
  for (int i = 0; i < s.n; ++i) data[i] = y[i];
  s.last_t = t;
  s.last_y.assign(y, y + s.n);
  if (!s.initialised) {
    Check(CVodeInit(s.memory, &Impl::Rhs, t, s.y), "CVodeInit");
    Check(CVodeSetUserData(s.memory, &s), "CVodeSetUserData");
    Check(CVodeSetErrHandlerFn(s.memory, &Impl::ErrorHandler, &s), "CVodeSetErrHandlerFn");
    Check(CVodeSStolerances(s.memory, s.options.rtol, s.options.atol), "CVodeSStolerances");
    Check(CVodeSetMaxStep(s.memory, s.options.max_step), "CVodeSetMaxStep");
    Check(CVodeSetMaxNumSteps(s.memory, s.options.max_steps_per_call), "CVodeSetMaxNumSteps");
    if (s.options.method == CvodeMethod::kAdams) {
      s.nonlinear = SUNNonlinSol_FixedPoint(s.y, 0, s.context);
      Check(CVodeSetNonlinearSolver(s.memory, s.nonlinear), "CVodeSetNonlinearSolver");
    } else {
      s.matrix = SUNDenseMatrix(s.n, s.n, s.context);
      s.linear = SUNLinSol_Dense(s.y, s.matrix, s.context);
      Check(CVodeSetLinearSolver(s.memory, s.linear, s.matrix), "CVodeSetLinearSolver");
    }
    Check(CVodeRootInit(s.memory, s.guards, &Impl::Guards), "CVodeRootInit");
    Check(CVodeSetNoInactiveRootWarn(s.memory), "CVodeSetNoInactiveRootWarn");
    s.initialised = true;
  } else {
    Accumulate();
    Check(CVodeReInit(s.memory, t, s.y), "CVodeReInit");
    s.totals.restarts += 1;
  }
}

void CvodeIntegrator::Restart(double t, const double* y, const GuardDirections& directions,
                              double t_stop) {
  Restart(t, y);
  SetGuardDirections(directions);
  SetStopTime(t_stop);
}

void CvodeIntegrator::Accumulate() {
  Impl& s = *impl_;
  const SolverStats c = s.Current();
  s.totals.steps += c.steps;
  s.totals.rhs_evals += c.rhs_evals;
  s.totals.root_evals += c.root_evals;
  s.totals.error_test_failures += c.error_test_failures;
  s.totals.nonlinear_failures += c.nonlinear_failures;
}

long CvodeIntegrator::close_root_restarts() const { return impl_->close_root_restarts; }

SolverStats CvodeIntegrator::Stats() const {
  SolverStats s = impl_->totals;
  const SolverStats c = impl_->Current();
  s.steps += c.steps;
  s.rhs_evals += c.rhs_evals;
  s.root_evals += c.root_evals;
  s.error_test_failures += c.error_test_failures;
  s.nonlinear_failures += c.nonlinear_failures;
  return s;
}

void CvodeIntegrator::SetGuardDirections(const GuardDirections& directions) {
  // CVODE knows -1, 0 (both) and +1 only, and has no way to leave a guard
  // out: a kNone guard is constant in the mode, so "both" sees no crossing.
  impl_->directions.resize(directions.size());
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const GuardDirection d = directions[i];
    impl_->directions[i] = d == GuardDirection::kRising ? 1 : d == GuardDirection::kFalling ? -1 : 0;
  }
  Check(CVodeSetRootDirection(impl_->memory, impl_->directions.data()), "CVodeSetRootDirection");
}

void CvodeIntegrator::SetStopTime(double t_stop) {
  impl_->t_stop = t_stop;
  impl_->has_stop = true;
  Check(CVodeSetStopTime(impl_->memory, t_stop), "CVodeSetStopTime");
}

bool CvodeIntegrator::RestartAtCloseRoots() {
  Impl& s = *impl_;
  // cvRcheck2 runs at the start of the step after a root return: a guard that
  // is exactly 0 at the root and still exactly 0 a round-off later (a wheel
  // left resting exactly on a surface it does not touch) is "Root found at
  // and very near t", CV_ILL_INPUT. A restart at that root hands the guard to
  // cvRcheck1, which deactivates a guard that is zero at the initial time
  // until it moves away from zero (CVODE's own treatment of zeros at t0).
  if (s.last_function != "cvRcheck2") return false;
  Restart(s.last_t, s.last_y.data());
  if (!s.directions.empty())
    Check(CVodeSetRootDirection(s.memory, s.directions.data()), "CVodeSetRootDirection");
  if (s.has_stop) SetStopTime(s.t_stop);
  s.close_root_restarts += 1;
  return true;
}

CvodeIntegrator::StepStatus CvodeIntegrator::Step(double* t, double* y) {
  Impl& s = *impl_;
  sunrealtype t_out = 0.0;
  // In one-step mode tout only gives the direction; the stop time bounds the step.
  s.last_function.clear();
  int flag = CVode(s.memory, *t + 1e6, s.y, &t_out, CV_ONE_STEP);
  if (flag == CV_ILL_INPUT && RestartAtCloseRoots()) {
    s.last_function.clear();
    flag = CVode(s.memory, *t + 1e6, s.y, &t_out, CV_ONE_STEP);
  }
  const double* data = N_VGetArrayPointer(s.y);
  if (flag < 0) {
    char* name = CVodeGetReturnFlagName(flag);
    error_ = std::string("CVODE: ") + (name ? name : "?") + (s.last_message.empty() ? "" : " (" + s.last_message + ")");
    std::free(name);
    return StepStatus::kFailed;
  }
  *t = t_out;
  for (int i = 0; i < s.n; ++i) y[i] = data[i];
  s.last_t = t_out;
  s.last_y.assign(data, data + s.n);
  if (flag == CV_ROOT_RETURN) return StepStatus::kRoot;
  if (flag == CV_TSTOP_RETURN) return StepStatus::kReachedStop;
  return StepStatus::kStepped;
}

void CvodeIntegrator::Interpolate(double t, double* y) const {
  Impl& s = *impl_;
  Check(CVodeGetDky(s.memory, t, 0, s.scratch), "CVodeGetDky");
  const double* data = N_VGetArrayPointer(s.scratch);
  for (int i = 0; i < s.n; ++i) y[i] = data[i];
}

std::vector<int> CvodeIntegrator::FiredGuards() const {
  std::vector<int> info(impl_->guards, 0);
  CVodeGetRootInfo(impl_->memory, info.data());
  return info;
}

}  // namespace stepsynth
