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

N_Vector vec(void* p) { return static_cast<N_Vector>(p); }

// CVODE's messages go into the RunFailure that check() throws, not to stderr.
void keep_message(int /*code*/, const char* module, const char* function, char* message, void* data) {
  *static_cast<std::string*>(data) = std::string(module) + " " + function + ": " + message;
}

}  // namespace

CvodeIntegrator::CvodeIntegrator(std::size_t state_count, RhsFunction rhs, RootFunction roots,
                                 std::vector<int> directions, const CvodeTolerances& tolerances, void* user)
    : callbacks_{rhs, roots, user}, roots_found_(directions.size(), 0) {
  WB_CHECK(tolerances.absolute.size() == state_count, "one absolute tolerance per state");
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  context_ = ctx;
  const auto n = static_cast<sunindextype>(state_count);
  y_ = N_VNew_Serial(n, ctx);
  abstol_ = N_VNew_Serial(n, ctx);
  WB_CHECK(y_ && abstol_, "N_VNew_Serial failed");
  for (std::size_t i = 0; i < state_count; ++i) {
    N_VGetArrayPointer(vec(y_))[i] = 0.0;
    N_VGetArrayPointer(vec(abstol_))[i] = tolerances.absolute[i];
  }
  mem_ = CVodeCreate(CV_ADAMS, ctx);
  WB_CHECK(mem_ != nullptr, "CVodeCreate failed");
  check(CVodeInit(mem_, rhs_adapter, 0.0, vec(y_)), "CVodeInit");
  check(CVodeSVtolerances(mem_, tolerances.relative, vec(abstol_)), "CVodeSVtolerances");
  check(CVodeSetUserData(mem_, &callbacks_), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(mem_, keep_message, &last_message_), "CVodeSetErrHandlerFn");
  solver_ = SUNNonlinSol_FixedPoint(vec(y_), /* m = */ 0, ctx);
  check(CVodeSetNonlinearSolver(mem_, static_cast<SUNNonlinearSolver>(solver_)), "CVodeSetNonlinearSolver");
  // The default of 500 steps per call is too low for long spans (DESIGN.md pitfalls).
  check(CVodeSetMaxNumSteps(mem_, 1000000), "CVodeSetMaxNumSteps");
  if (!directions.empty()) {
    check(CVodeRootInit(mem_, static_cast<int>(directions.size()), root_adapter), "CVodeRootInit");
    check(CVodeSetRootDirection(mem_, directions.data()), "CVodeSetRootDirection");
    check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
  }
}

CvodeIntegrator::~CvodeIntegrator() {
  if (mem_) CVodeFree(&mem_);
  if (solver_) SUNNonlinSolFree(static_cast<SUNNonlinearSolver>(solver_));
  if (y_) N_VDestroy(vec(y_));
  if (abstol_) N_VDestroy(vec(abstol_));
  if (context_) {
    SUNContext ctx = static_cast<SUNContext>(context_);
    SUNContext_Free(&ctx);
  }
}

void CvodeIntegrator::check(int flag, const char* call) const {
  if (flag < 0) {
    throw RunFailure(std::string("CVODE: ") + call + " failed with flag " + std::to_string(flag) + " at t = " +
                     std::to_string(t_) + " s: " + last_message_);
  }
}

void CvodeIntegrator::reinit(double t_s, const double* y) {
  double* data = N_VGetArrayPointer(vec(y_));
  const auto n = static_cast<std::size_t>(N_VGetLength(vec(y_)));
  for (std::size_t i = 0; i < n; ++i) data[i] = y[i];
  long n_steps = 0;
  CVodeGetNumSteps(mem_, &n_steps);  // CVodeReInit zeroes the counter: keep the total
  steps_before_reinit_ += n_steps;
  check(CVodeReInit(mem_, t_s, vec(y_)), "CVodeReInit");
  ++reinits_;
  t_ = t_s;
}

AdvanceResult CvodeIntegrator::advance(double t_stop_s) {
  if (t_stop_s <= t_) return AdvanceResult::kReached;
  check(CVodeSetStopTime(mem_, t_stop_s), "CVodeSetStopTime");
  sunrealtype t_reached = t_;
  const int flag = CVode(mem_, t_stop_s, vec(y_), &t_reached, CV_NORMAL);
  check(flag, "CVode");
  t_ = t_reached;
  if (flag == CV_ROOT_RETURN) {
    check(CVodeGetRootInfo(mem_, roots_found_.data()), "CVodeGetRootInfo");
    return AdvanceResult::kRoot;
  }
  return AdvanceResult::kReached;
}

const double* CvodeIntegrator::state() const { return N_VGetArrayPointer(vec(y_)); }

long CvodeIntegrator::steps() const {
  long n = 0;
  CVodeGetNumSteps(mem_, &n);
  return steps_before_reinit_ + n;
}

}  // namespace wb
