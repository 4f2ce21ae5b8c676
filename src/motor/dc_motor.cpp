// Wheel motor model and its CVODE integrator (see dc_motor.h for the model).
//
// How the integration is organised, and why (figures measured on the 2-core dev machine,
// g++ 12 -O2, default MotorConfig, dt = 10 ms, random wheel-speed targets in +-15 rad/s through
// driverVoltages, accuracy against the exact matrix-exponential solution over 60 s):
//
// - One CVODE instance (BDF, SUNDenseMatrix + SUNLinSol_Dense, analytic constant Jacobian) is
//   created per integrator and kept: a voltage change only calls CVodeReInit at the current time
//   and state, so the linear solver and matrix are never re-created.
// - While the voltages stay the same, CVODE continues across ticks; CVodeSetStopTime(t + dt)
//   makes every call end exactly on the tick. Once the transient has decayed the natural step is
//   longer than a tick, so a continued tick costs one internal step (~1.1 us).
// - At the equilibrium of the voltages in force (currents and speeds within absolute_tolerance
//   of the closed-form steady state, i = b V / (Kt Ke + b R), w = Kt V / (Kt Ke + b R)) CVODE
//   is skipped and the angles advance by w dt exactly (~10 ns a tick). The angle this ignores is
//   about tau_m * (remaining speed error) < 2e-7 rad once.
// - The angle states are integrated relative to the angle at the last (re-)initialisation, so
//   their relative tolerance does not loosen as the wheels roll up thousands of radians.
// - What a re-initialisation costs: the voltage step excites the electrical mode
//   (L/R = 2 ms, eigenvalue about -495 1/s), and CVODE must resolve it until it has decayed
//   below tolerance, about 10-20 ms later. BDF restarts at order 1 and changes step or order
//   only every q+1 steps, so the first tick after a change takes ~37 internal steps and the
//   next one ~6: ~45 steps, ~50 us, per voltage change. The knobs barely move it (steps per
//   tick with changes every 50 ms, rtol 1e-4):
//     CVodeSetInitStep 2e-5 / 1e-4 / 5e-4 s vs CVODE's own estimate: 12.3 / 12.5 / 12.5 vs 12.3
//     max order 3 / 4 / 5: 14.0 / 12.0 / 12.3 (order 4 also ~5% cheaper in time: chosen)
//     rtol 1e-3 / 3e-4 / 1e-4: 8.5 / 10.3 / 12.0 steps, max speed error 2.5e-3 / 5.8e-4 /
//       2.7e-4 rad/s (1e-3 breaks the 1e-3 rad/s speed budget of the tests)
//     looser atol on the currents (1e-3 A): -25% steps, but the speed error doubles
//     CVodeSetEtaFixedStepBounds, CVodeSetLSetupFrequency, CVodeSetDeltaGammaMaxLSetup,
//     CVodeSetJacEvalFrequency, fused N_Vector ops: within +-5%, or slower; left at defaults.
//     CVodeSetMaxStep: not set (a tick's stop time already bounds the step).
//   So the tolerances are the config's (rtol 1e-4, atol 1e-6 for A, rad/s and rad), and the
//   cost per tick is roughly 50 us / (ticks between voltage changes) + 1 us.
// - Measured cost per 10 ms tick and accuracy (rtol 1e-4, atol 1e-6, max order 4, unloaded
//   machine, tune program; benchmarks/motor_bench.cpp gives the same steps/tick):
//     at rest: 0.01 us; constant voltages, accelerating: 1.9 us (1.7 steps);
//     changes every 10 ms: 44 us (38 steps), max speed error 8.9e-5 rad/s;
//     every 50 ms: 14 us (12 steps), 2.7e-4 rad/s;  every 70 ms: 11 us (9.2 steps), 5.1e-4;
//     every 100 ms: 8 us (7 steps), 5.5e-4 rad/s;   every 3 s: 1.3 us (1.3 steps), 7.4e-4;
//     wheel angle error at most 1.4e-4 rad after 60 s in every pattern (2.4e-6 rad per s).
//   A linear model with piecewise-constant input also has an exact zero-order-hold
//   discretisation (x+ = Phi x + Gamma u, one 4x4 matrix exponential per dt): ~6 ns a tick.

#include "marblebot/motor/dc_motor.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>

#include "marblebot/core/error.h"

namespace marblebot {

WheelMotorState motorDerivative(const MotorConfig& m, const WheelMotorState& s,
                                const MotorVoltages& v) {
  const double L = m.inductance_h, R = m.resistance_ohm, J = m.inertia_kg_m2;
  const double Kt = m.torque_constant_nm_per_a, Ke = m.back_emf_v_s_per_rad;
  const double b = m.viscous_friction_nm_s;
  WheelMotorState d;
  d.current_left_a = (v.left_v - R * s.current_left_a - Ke * s.omega_left_rad_s) / L;
  d.omega_left_rad_s = (Kt * s.current_left_a - b * s.omega_left_rad_s) / J;
  d.angle_left_rad = s.omega_left_rad_s;
  d.current_right_a = (v.right_v - R * s.current_right_a - Ke * s.omega_right_rad_s) / L;
  d.omega_right_rad_s = (Kt * s.current_right_a - b * s.omega_right_rad_s) / J;
  d.angle_right_rad = s.omega_right_rad_s;
  return d;
}

double steadyStateVoltage(const MotorConfig& m, double omega_rad_s) {
  return m.back_emf_v_s_per_rad * omega_rad_s +
         m.viscous_friction_nm_s * m.resistance_ohm * omega_rad_s / m.torque_constant_nm_per_a;
}

MotorVoltages driverVoltages(const MotorConfig& m, double omega_left_target_rad_s,
                             double omega_right_target_rad_s) {
  auto clamp = [&](double v) {
    const double s = m.supply_voltage_v;
    return v > s ? s : (v < -s ? -s : v);
  };
  return {clamp(steadyStateVoltage(m, omega_left_target_rad_s)),
          clamp(steadyStateVoltage(m, omega_right_target_rad_s))};
}

double mechanicalTimeConstant(const MotorConfig& m) {
  return m.inertia_kg_m2 * m.resistance_ohm /
         (m.torque_constant_nm_per_a * m.back_emf_v_s_per_rad +
          m.viscous_friction_nm_s * m.resistance_ohm);
}

namespace {

// CVODE state layout: per wheel (current, speed, angle since the last re-initialisation).
constexpr sunindextype kStates = 6;

// Highest BDF order: 4 measured about 5% cheaper than 5 at equal accuracy (notes above).
constexpr int kMaxOrder = 4;

}  // namespace

struct MotorIntegrator::Impl {
  MotorConfig motor;
  WheelMotorState state;
  double t = 0.0;
  MotorVoltages in_force;  // the voltages CVODE integrates with
  MotorVoltages pending;   // set by setVoltages(), in force from the next advance()
  bool needs_reinit = false;
  // Angles at the last (re-)initialisation; CVODE integrates the angle travelled since then,
  // so the angle components stay small and their error weights mean something.
  double angle_base_left = 0.0;
  double angle_base_right = 0.0;
  MotorIntegratorStats stats;
  long steps_before = 0;  // counters of the CVODE runs before the last re-initialisation
  long rhs_before = 0;

  // ODE coefficients, per wheel: di/dt = a_ii i + a_iw w + V / L, dw/dt = a_wi i + a_ww w.
  double a_ii = 0, a_iw = 0, inv_l = 0, a_wi = 0, a_ww = 0;
  double omega_per_volt = 0;    // steady-state speed per volt
  double current_per_volt = 0;  // steady-state current per volt

  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  SUNMatrix jac = nullptr;
  SUNLinearSolver solver = nullptr;
  void* cvode = nullptr;
  std::string last_error;

  Impl(const MotorConfig& m, const WheelMotorState& initial);
  ~Impl();
  void setUpSolver(const MotorConfig& m);  // vectors, matrix, linear solver, CVODE options
  void release();                          // frees whatever was created
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void check(int flag, const char* what) const;
  void loadState();
  bool atEquilibrium() const;
  void collectCounters();

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user);
  static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user,
                      N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);
  static void errorHandler(int code, const char* module, const char* function, char* msg,
                           void* user);
};

MotorIntegrator::Impl::Impl(const MotorConfig& m, const WheelMotorState& initial)
    : motor(m), state(initial) {
  const double L = m.inductance_h, R = m.resistance_ohm, J = m.inertia_kg_m2;
  const double Kt = m.torque_constant_nm_per_a, Ke = m.back_emf_v_s_per_rad;
  const double b = m.viscous_friction_nm_s;
  MB_ASSERT(L > 0 && R > 0 && J > 0 && Kt > 0 && Ke > 0 && b >= 0,
            "motor parameters must be positive (validated config expected)");
  a_ii = -R / L;
  a_iw = -Ke / L;
  inv_l = 1.0 / L;
  a_wi = Kt / J;
  a_ww = -b / J;
  omega_per_volt = Kt / (Kt * Ke + b * R);
  current_per_volt = b / (Kt * Ke + b * R);

  if (SUNContext_Create(nullptr, &ctx) != 0) throw RunError("SUNDIALS: SUNContext_Create failed");
  // A constructor that throws runs no destructor: free what was made before rethrowing.
  try {
    setUpSolver(m);
  } catch (...) {
    release();
    throw;
  }
}

void MotorIntegrator::Impl::setUpSolver(const MotorConfig& m) {
  y = N_VNew_Serial(kStates, ctx);
  abstol = N_VNew_Serial(kStates, ctx);
  jac = SUNDenseMatrix(kStates, kStates, ctx);
  solver = SUNLinSol_Dense(y, jac, ctx);
  cvode = CVodeCreate(CV_BDF, ctx);
  if (!y || !abstol || !jac || !solver || !cvode) {
    throw RunError("SUNDIALS: could not allocate the motor integrator");
  }
  check(CVodeSetErrHandlerFn(cvode, &Impl::errorHandler, this), "CVodeSetErrHandlerFn");
  loadState();
  check(CVodeInit(cvode, &Impl::rhs, t, y), "CVodeInit");
  // One absolute tolerance for currents (A), speeds (rad/s) and angles since the last
  // re-initialisation (rad); see the notes at the top of this file.
  N_VConst(m.absolute_tolerance, abstol);
  check(CVodeSVtolerances(cvode, m.relative_tolerance, abstol), "CVodeSVtolerances");
  check(CVodeSetUserData(cvode, this), "CVodeSetUserData");
  // The matrix and the solver are created once and kept across CVodeReInit.
  check(CVodeSetLinearSolver(cvode, solver, jac), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(cvode, &Impl::jacobian), "CVodeSetJacFn");
  check(CVodeSetMaxOrd(cvode, kMaxOrder), "CVodeSetMaxOrd");
  // Each tick ends at CVodeSetStopTime, so a tick's work is bounded anyway; the limit on steps
  // per call only has to stop a runaway (e.g. absurd tolerances) from hanging the run.
  check(CVodeSetMaxNumSteps(cvode, 5000), "CVodeSetMaxNumSteps");
}

MotorIntegrator::Impl::~Impl() {
  release();
}

void MotorIntegrator::Impl::release() {
  if (cvode) CVodeFree(&cvode);
  if (solver) SUNLinSolFree(solver);
  if (jac) SUNMatDestroy(jac);
  if (abstol) N_VDestroy(abstol);
  if (y) N_VDestroy(y);
  if (ctx) SUNContext_Free(&ctx);
  cvode = nullptr;
  solver = nullptr;
  jac = nullptr;
  abstol = y = nullptr;
  ctx = nullptr;
}

void MotorIntegrator::Impl::check(int flag, const char* what) const {
  if (flag < 0) {
    // CVodeGetReturnFlagName returns a malloc'ed string that the caller frees.
    char* name = CVodeGetReturnFlagName(flag);
    const std::string flag_name = name ? name : "?";
    std::free(name);
    throw RunError(std::string("motor integration: ") + what + " failed with CVODE flag " +
                   std::to_string(flag) + " (" + flag_name + ")" +
                   (last_error.empty() ? "" : ": " + last_error));
  }
}

void MotorIntegrator::Impl::loadState() {
  angle_base_left = state.angle_left_rad;
  angle_base_right = state.angle_right_rad;
  sunrealtype* v = N_VGetArrayPointer(y);
  v[0] = state.current_left_a;
  v[1] = state.omega_left_rad_s;
  v[2] = 0.0;
  v[3] = state.current_right_a;
  v[4] = state.omega_right_rad_s;
  v[5] = 0.0;
}

bool MotorIntegrator::Impl::atEquilibrium() const {
  const double tol = motor.absolute_tolerance;
  return std::abs(state.current_left_a - current_per_volt * in_force.left_v) <= tol &&
         std::abs(state.omega_left_rad_s - omega_per_volt * in_force.left_v) <= tol &&
         std::abs(state.current_right_a - current_per_volt * in_force.right_v) <= tol &&
         std::abs(state.omega_right_rad_s - omega_per_volt * in_force.right_v) <= tol;
}

void MotorIntegrator::Impl::collectCounters() {
  long steps = 0, rhs_evals = 0;
  CVodeGetNumSteps(cvode, &steps);
  CVodeGetNumRhsEvals(cvode, &rhs_evals);
  stats.internal_steps = static_cast<std::uint64_t>(steps_before + steps);
  stats.rhs_evaluations = static_cast<std::uint64_t>(rhs_before + rhs_evals);
}

int MotorIntegrator::Impl::rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
  const auto& p = *static_cast<const Impl*>(user);
  const sunrealtype* x = N_VGetArrayPointer(y);
  sunrealtype* d = N_VGetArrayPointer(ydot);
  d[0] = p.a_ii * x[0] + p.a_iw * x[1] + p.inv_l * p.in_force.left_v;
  d[1] = p.a_wi * x[0] + p.a_ww * x[1];
  d[2] = x[1];
  d[3] = p.a_ii * x[3] + p.a_iw * x[4] + p.inv_l * p.in_force.right_v;
  d[4] = p.a_wi * x[3] + p.a_ww * x[4];
  d[5] = x[4];
  return 0;
}

int MotorIntegrator::Impl::jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix J, void* user,
                                    N_Vector, N_Vector, N_Vector) {
  const auto& p = *static_cast<const Impl*>(user);
  SUNMatZero(J);
  for (sunindextype o = 0; o < kStates; o += 3) {
    SM_ELEMENT_D(J, o + 0, o + 0) = p.a_ii;
    SM_ELEMENT_D(J, o + 0, o + 1) = p.a_iw;
    SM_ELEMENT_D(J, o + 1, o + 0) = p.a_wi;
    SM_ELEMENT_D(J, o + 1, o + 1) = p.a_ww;
    SM_ELEMENT_D(J, o + 2, o + 1) = 1.0;
  }
  return 0;
}

void MotorIntegrator::Impl::errorHandler(int, const char* module, const char* function, char* msg,
                                         void* user) {
  static_cast<Impl*>(user)->last_error = std::string(module ? module : "") + "/" +
                                         (function ? function : "") + ": " + (msg ? msg : "");
}

MotorIntegrator::MotorIntegrator(const MotorConfig& motor, const WheelMotorState& initial)
    : impl_(std::make_unique<Impl>(motor, initial)) {}
MotorIntegrator::~MotorIntegrator() = default;
MotorIntegrator::MotorIntegrator(MotorIntegrator&&) noexcept = default;
MotorIntegrator& MotorIntegrator::operator=(MotorIntegrator&&) noexcept = default;

void MotorIntegrator::setVoltages(const MotorVoltages& voltages) {
  MB_ASSERT(impl_, "setVoltages() on a moved-from MotorIntegrator");
  MB_ASSERT(std::isfinite(voltages.left_v) && std::isfinite(voltages.right_v),
            "motor voltages must be finite");
  impl_->pending = voltages;
}

const WheelMotorState& MotorIntegrator::advance(double dt_s) {
  MB_ASSERT(impl_, "advance() on a moved-from MotorIntegrator");
  MB_ASSERT(dt_s > 0.0 && std::isfinite(dt_s), "advance() needs a finite dt > 0");
  Impl& p = *impl_;
  ++p.stats.advances;
  if (!(p.pending == p.in_force)) {
    p.in_force = p.pending;
    p.needs_reinit = true;
  }
  const double t_end = p.t + dt_s;
  if (p.atEquilibrium()) {
    p.state.angle_left_rad += p.state.omega_left_rad_s * dt_s;
    p.state.angle_right_rad += p.state.omega_right_rad_s * dt_s;
    p.t = t_end;
    p.needs_reinit = true;  // CVODE's copy of the state is stale now
    ++p.stats.skipped_at_rest;
    return p.state;
  }
  if (p.needs_reinit) {
    p.collectCounters();
    p.steps_before = static_cast<long>(p.stats.internal_steps);
    p.rhs_before = static_cast<long>(p.stats.rhs_evaluations);
    p.loadState();
    p.check(CVodeReInit(p.cvode, p.t, p.y), "CVodeReInit");
    p.needs_reinit = false;
    ++p.stats.reinitialisations;
  }
  p.check(CVodeSetStopTime(p.cvode, t_end), "CVodeSetStopTime");
  sunrealtype t_reached = p.t;
  p.last_error.clear();
  p.check(CVode(p.cvode, t_end, p.y, &t_reached, CV_NORMAL), "CVode");
  const sunrealtype* v = N_VGetArrayPointer(p.y);
  p.state.current_left_a = v[0];
  p.state.omega_left_rad_s = v[1];
  p.state.angle_left_rad = p.angle_base_left + v[2];
  p.state.current_right_a = v[3];
  p.state.omega_right_rad_s = v[4];
  p.state.angle_right_rad = p.angle_base_right + v[5];
  p.t = t_end;
  p.collectCounters();
  return p.state;
}

void MotorIntegrator::resetState(const WheelMotorState& state) {
  MB_ASSERT(impl_, "resetState() on a moved-from MotorIntegrator");
  impl_->state = state;
  impl_->needs_reinit = true;
}

const WheelMotorState& MotorIntegrator::state() const {
  return impl_->state;
}
double MotorIntegrator::time() const {
  return impl_->t;
}
const MotorIntegratorStats& MotorIntegrator::stats() const {
  return impl_->stats;
}

}  // namespace marblebot
