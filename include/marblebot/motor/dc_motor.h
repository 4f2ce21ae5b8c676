#pragma once
// Wheel motor dynamics of the differential-drive robot: one permanent-magnet DC motor per
// wheel, parameters referred to the wheel shaft (gearbox included). Per wheel
//     L di/dt = V - R i - Ke w
//     J dw/dt = Kt i - b w
// (current i in A, wheel speed w in rad/s, voltage V in V). Linear and stiff (L/R is a few ms,
// J R / (Kt Ke + b R) a few tenths of a second), integrated with SUNDIALS CVODE (BDF, dense
// linear solver, analytic Jacobian); the wheel angles ride along as two more states.
// Source: any DC motor text, e.g. Franklin, Powell & Emami-Naeini, Feedback Control of Dynamic
// Systems, section 2.3. Cost per tick and accuracy: see the notes in src/motor/dc_motor.cpp.
//
// Used by the simulator (the true wheels) and by control (the robot's model of its wheels).
// No SUNDIALS types in this header.
#include <cstdint>
#include <memory>

#include "marblebot/core/config.h"

namespace marblebot {

/// State of both wheel motors. The wheel angles (integrals of the speeds, dphi/dt = w) are
/// integrated with the rest, so the distance each wheel rolled in a tick is exact.
struct WheelMotorState {
  double current_left_a = 0.0;
  double omega_left_rad_s = 0.0;
  double angle_left_rad = 0.0;
  double current_right_a = 0.0;
  double omega_right_rad_s = 0.0;
  double angle_right_rad = 0.0;
};

/// Voltages applied to the two motors (V).
struct MotorVoltages {
  double left_v = 0.0;
  double right_v = 0.0;
  bool operator==(const MotorVoltages&) const = default;
};

/// Time derivative of the state for constant voltages (the ODE's right-hand side).
WheelMotorState motorDerivative(const MotorConfig& motor, const WheelMotorState& state,
                                const MotorVoltages& voltages);

/// Steady-state voltage that holds a wheel at omega_rad_s (Ke w + b R w / Kt), not limited.
double steadyStateVoltage(const MotorConfig& motor, double omega_rad_s);

/// The open-loop driver: the steady-state voltage for each wheel's target speed, limited to
/// +-supply_voltage_v.
MotorVoltages driverVoltages(const MotorConfig& motor, double omega_left_target_rad_s,
                             double omega_right_target_rad_s);

/// Mechanical time constant J R / (Kt Ke + b R) (s).
double mechanicalTimeConstant(const MotorConfig& motor);

/// Counters of the integrator, for profiles and benchmarks.
struct MotorIntegratorStats {
  std::uint64_t advances = 0;           ///< calls to advance()
  std::uint64_t reinitialisations = 0;  ///< CVODE re-initialisations (voltages changed, resetState)
  std::uint64_t skipped_at_rest = 0;    ///< advances skipped because the state was at equilibrium
  std::uint64_t internal_steps = 0;     ///< CVODE internal steps taken
  std::uint64_t rhs_evaluations = 0;    ///< right-hand side evaluations
};

/// Integrates the two-motor ODE with CVODE under piecewise-constant voltages.
/// CVODE is re-initialised only when the voltages change; while they stay the same it
/// continues across calls (CVodeSetStopTime bounds each call). When the state is at the
/// equilibrium of the applied voltages (within tolerance), advance() skips the solver.
class MotorIntegrator {
 public:
  explicit MotorIntegrator(const MotorConfig& motor, const WheelMotorState& initial = {});
  ~MotorIntegrator();
  MotorIntegrator(const MotorIntegrator&) = delete;
  MotorIntegrator& operator=(const MotorIntegrator&) = delete;
  MotorIntegrator(MotorIntegrator&&) noexcept;
  MotorIntegrator& operator=(MotorIntegrator&&) noexcept;

  /// Sets the voltages from now on (takes effect at the next advance()).
  void setVoltages(const MotorVoltages& voltages);
  /// Integrates over dt_s (finite, > 0; else InternalError) and returns the state at the end.
  /// At equilibrium the solver is skipped and the angles advance by w dt_s exactly.
  /// Throws RunError (with the CVODE flag) if CVODE fails.
  const WheelMotorState& advance(double dt_s);
  /// Replaces the state (e.g. a stall); re-initialises the solver.
  void resetState(const WheelMotorState& state);

  const WheelMotorState& state() const;
  double time() const;  ///< integrator time (s) since construction
  const MotorIntegratorStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace marblebot
