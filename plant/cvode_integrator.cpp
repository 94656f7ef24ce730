#include "plant/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <string>

#include "core/error.hpp"

namespace wb {
namespace {

// CVODE calls these with N_Vectors; they forward plain arrays to the plant.
int rhs_adapter(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  const auto* cb = static_cast<const CvodeCallbacks*>(data);
  return cb->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), cb->user);
}

int root_adapter(sunrealtype t, N_Vector y, sunrealtype* g, void* data) {
  const auto* cb = static_cast<const CvodeCallbacks*>(data);
  return cb->roots(t, N_VGetArrayPointer(y), g, cb->user);
}

// CVODE's messages go into the RunFailure that check() throws, not to stderr.
void keep_message(int /*code*/, const char* module, const char* function, char* message, void* data) {
  *static_cast<std::string*>(data) = std::string(module) + " " + function + ": " + message;
}

void free_context(void* p) {
  SUNContext ctx = static_cast<SUNContext>(p);
  SUNContext_Free(&ctx);
}
void free_vector(void* p) { N_VDestroy(static_cast<N_Vector>(p)); }
void free_solver(void* p) { SUNNonlinSolFree(static_cast<SUNNonlinearSolver>(p)); }
void free_cvode(void* p) { CVodeFree(&p); }

}  // namespace

template <typename T>
T* CvodeIntegrator::check_created(T* object, const char* call) const {
  if (object == nullptr) throw RunFailure(std::string("CVODE: ") + call + " failed: " + last_message_);
  return object;
}

CvodeIntegrator::CvodeIntegrator(std::size_t state_count, RhsFunction rhs, RootFunction roots,
                                 std::vector<int> directions, const CvodeTolerances& tolerances, void* user)
    : context_(nullptr, {free_context}),
      y_(nullptr, {free_vector}),
      abstol_(nullptr, {free_vector}),
      solver_(nullptr, {free_solver}),
      mem_(nullptr, {free_cvode}),
      callbacks_{rhs, roots, user},
      roots_found_(directions.size(), 0) {
  WB_CHECK(tolerances.absolute.size() == state_count, "one absolute tolerance per state");
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  context_.reset(ctx);
  const auto n = static_cast<sunindextype>(state_count);
  y_.reset(check_created(N_VNew_Serial(n, ctx), "N_VNew_Serial"));
  abstol_.reset(check_created(N_VNew_Serial(n, ctx), "N_VNew_Serial"));
  N_Vector y = static_cast<N_Vector>(y_.get());
  N_Vector abstol = static_cast<N_Vector>(abstol_.get());
  for (std::size_t i = 0; i < state_count; ++i) {
    N_VGetArrayPointer(y)[i] = 0.0;
    N_VGetArrayPointer(abstol)[i] = tolerances.absolute[i];
  }
  mem_.reset(check_created(CVodeCreate(CV_ADAMS, ctx), "CVodeCreate"));
  void* mem = mem_.get();
  check(CVodeSetErrHandlerFn(mem, keep_message, &last_message_), "CVodeSetErrHandlerFn");
  check(CVodeInit(mem, rhs_adapter, 0.0, y), "CVodeInit");
  check(CVodeSVtolerances(mem, tolerances.relative, abstol), "CVodeSVtolerances");
  check(CVodeSetUserData(mem, &callbacks_), "CVodeSetUserData");
  solver_.reset(check_created(SUNNonlinSol_FixedPoint(y, /* m = */ 0, ctx), "SUNNonlinSol_FixedPoint"));
  check(CVodeSetNonlinearSolver(mem, static_cast<SUNNonlinearSolver>(solver_.get())), "CVodeSetNonlinearSolver");
  // The default of 500 steps per call is too low for long spans (SUNDIALS 6.4's default).
  check(CVodeSetMaxNumSteps(mem, 1000000), "CVodeSetMaxNumSteps");
  if (!directions.empty()) {
    check(CVodeRootInit(mem, static_cast<int>(directions.size()), root_adapter), "CVodeRootInit");
    check(CVodeSetRootDirection(mem, directions.data()), "CVodeSetRootDirection");
    check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
  }
}

void CvodeIntegrator::check(int flag, const char* call) const {
  if (flag < 0) {
    throw RunFailure(std::string("CVODE: ") + call + " failed with flag " + std::to_string(flag) + " at t = " +
                     std::to_string(t_) + " s: " + last_message_);
  }
}

void CvodeIntegrator::reinit(double t_s, const double* y) {
  N_Vector state = static_cast<N_Vector>(y_.get());
  double* data = N_VGetArrayPointer(state);
  const auto n = static_cast<std::size_t>(N_VGetLength(state));
  for (std::size_t i = 0; i < n; ++i) data[i] = y[i];
  long n_steps = 0;
  check(CVodeGetNumSteps(mem_.get(), &n_steps), "CVodeGetNumSteps");  // CVodeReInit zeroes it: keep the total
  steps_before_reinit_ += n_steps;
  check(CVodeReInit(mem_.get(), t_s, state), "CVodeReInit");
  ++reinits_;
  t_ = t_s;
}

AdvanceResult CvodeIntegrator::advance(double t_stop_s) {
  if (t_stop_s <= t_) return AdvanceResult::kReached;
  check(CVodeSetStopTime(mem_.get(), t_stop_s), "CVodeSetStopTime");
  sunrealtype t_reached = t_;
  const int flag = CVode(mem_.get(), t_stop_s, static_cast<N_Vector>(y_.get()), &t_reached, CV_NORMAL);
  check(flag, "CVode");
  t_ = t_reached;
  if (flag == CV_ROOT_RETURN) {
    check(CVodeGetRootInfo(mem_.get(), roots_found_.data()), "CVodeGetRootInfo");
    return AdvanceResult::kRoot;
  }
  return AdvanceResult::kReached;
}

const double* CvodeIntegrator::state() const { return N_VGetArrayPointer(static_cast<N_Vector>(y_.get())); }

long CvodeIntegrator::steps() const {
  long n = 0;
  check(CVodeGetNumSteps(mem_.get(), &n), "CVodeGetNumSteps");
  return steps_before_reinit_ + n;
}

}  // namespace wb
