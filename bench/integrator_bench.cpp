/// @file
/// Why the longitudinal plant integrates with fixed-step RK4 (plant/rk4_integrator.hpp): the same
/// two-state truck ODE with the same input jumping every 10 ms tick, integrated for 1800 s by
///   - CVODE (Adams) restarted at every tick, so the pedal step is taken exactly;
///   - CVODE run across ticks with a stop time each tick (its history spans the input jumps);
///   - ARKODE's explicit RK at a fixed 10 ms step (ERKStep, order 4) with root finding;
///   - Rk4Integrator, one step per tick, with event location.
/// Run: build/bench/wb_integrator_bench (compare within one run; the machines are shared).

#include <arkode/arkode_erkstep.h>
#include <benchmark/benchmark.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>

#include "core/linear_table.hpp"
#include "core/units.hpp"
#include "plant/rk4_integrator.hpp"

namespace {

constexpr int kTicks = 180000;  // 1800 s of 10 ms ticks
constexpr double kTick = 0.01;

// The foundation truck in 6th gear on a rolling road: v̇ = (T(ω)·p·R·η/r − C_r·m·g·cos θ − ½ρC_dA·v²
// − m·g·sin θ)/M, ṡ = v, with the engine's full-load map and a pedal that changes every tick.
struct Truck {
  wb::LinearTable full_load{{62.8, 83.8, 104.7, 125.7, 209.4, 230.4, 251.3, 272.3}, {350, 450, 600, 700, 700, 645, 593, 0}};
  double pedal = 0.5;
  double accel(double s, double v) const {
    const double ratio = 0.78 * 5.43, r = 0.5, m = 18500.0, mass = m + 300.0;
    const double grade = 0.02 * std::sin(s / 500.0);
    const double traction = pedal * full_load(v / r * ratio) * ratio * 0.92 / r;
    return (traction - 0.0065 * m * wb::kGravity * std::cos(grade) - 3.15 * v * v - m * wb::kGravity * std::sin(grade)) / mass;
  }
  void next_tick(int k) { pedal = 0.5 + 0.1 * std::sin(0.37 * k); }
};

int sundials_rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
  const double* a = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  d[0] = a[1];
  d[1] = static_cast<const Truck*>(user)->accel(a[0], a[1]);
  return 0;
}

int sundials_roots(sunrealtype, N_Vector y, sunrealtype* g, void*) {
  g[0] = N_VGetArrayPointer(y)[1];  // standstill, as the plant watches
  return 0;
}

void cvode(benchmark::State& state, bool restart_every_tick) {
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  for (auto _ : state) {
    Truck truck;
    N_Vector y = N_VNew_Serial(2, ctx);
    N_VGetArrayPointer(y)[0] = 0.0;
    N_VGetArrayPointer(y)[1] = 20.0;
    void* mem = CVodeCreate(CV_ADAMS, ctx);
    CVodeInit(mem, sundials_rhs, 0.0, y);
    CVodeSStolerances(mem, 1e-7, 1e-7);
    CVodeSetUserData(mem, &truck);
    SUNNonlinearSolver nls = SUNNonlinSol_FixedPoint(y, 0, ctx);
    CVodeSetNonlinearSolver(mem, nls);
    CVodeSetMaxNumSteps(mem, 100000);
    CVodeRootInit(mem, 1, sundials_roots);
    double t = 0.0;
    for (int k = 1; k <= kTicks; ++k) {
      if (restart_every_tick) CVodeReInit(mem, t, y);
      CVodeSetStopTime(mem, k * kTick);
      CVode(mem, k * kTick, y, &t, CV_NORMAL);
      truck.next_tick(k);
    }
    benchmark::DoNotOptimize(N_VGetArrayPointer(y)[1]);
    CVodeFree(&mem);
    SUNNonlinSolFree(nls);
    N_VDestroy(y);
  }
  SUNContext_Free(&ctx);
  state.counters["ns_per_tick"] = benchmark::Counter(kTicks, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_CvodeRestartedEveryTick(benchmark::State& state) { cvode(state, true); }
BENCHMARK(BM_CvodeRestartedEveryTick)->Unit(benchmark::kMillisecond);

void BM_CvodeAcrossTicks(benchmark::State& state) { cvode(state, false); }
BENCHMARK(BM_CvodeAcrossTicks)->Unit(benchmark::kMillisecond);

void BM_ArkodeErkFixedStep(benchmark::State& state) {
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  for (auto _ : state) {
    Truck truck;
    N_Vector y = N_VNew_Serial(2, ctx);
    N_VGetArrayPointer(y)[0] = 0.0;
    N_VGetArrayPointer(y)[1] = 20.0;
    void* mem = ERKStepCreate(sundials_rhs, 0.0, y, ctx);
    ERKStepSetOrder(mem, 4);
    ERKStepSetFixedStep(mem, kTick);
    ERKStepSetUserData(mem, &truck);
    ERKStepRootInit(mem, 1, sundials_roots);
    double t = 0.0;
    for (int k = 1; k <= kTicks; ++k) {
      ERKStepSetStopTime(mem, k * kTick);
      ERKStepEvolve(mem, k * kTick, y, &t, ARK_NORMAL);
      truck.next_tick(k);
    }
    benchmark::DoNotOptimize(N_VGetArrayPointer(y)[1]);
    ERKStepFree(&mem);
    N_VDestroy(y);
  }
  SUNContext_Free(&ctx);
  state.counters["ns_per_tick"] = benchmark::Counter(kTicks, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ArkodeErkFixedStep)->Unit(benchmark::kMillisecond);

class TruckOde final : public wb::OdeSystem {
 public:
  explicit TruckOde(const Truck& truck) : truck_(truck) {}
  std::size_t state_count() const override { return 2; }
  void calc_derivatives(double, const double* y, double* ydot) const override {
    ydot[0] = y[1];
    ydot[1] = truck_.accel(y[0], y[1]);
  }
  std::size_t root_count() const override { return 1; }
  void calc_roots(double, const double* y, double* g) const override { g[0] = y[1]; }

 private:
  const Truck& truck_;
};

void BM_Rk4Integrator(benchmark::State& state) {
  for (auto _ : state) {
    Truck truck;
    const TruckOde ode(truck);
    wb::Rk4Integrator rk4(ode);
    double t = 0.0;
    double y[2] = {0.0, 20.0};
    for (int k = 1; k <= kTicks; ++k) {
      rk4.advance(t, y, k * kTick, kTick);
      truck.next_tick(k);
    }
    benchmark::DoNotOptimize(y[1]);
  }
  state.counters["ns_per_tick"] = benchmark::Counter(kTicks, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Rk4Integrator)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
