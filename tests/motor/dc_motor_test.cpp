// Tests of the wheel motor model against independent truth: the exact solution of the linear
// ODE by matrix exponential (written here from the physics, not from motorDerivative), closed
// form steady states, and hand-computed derivatives.
#include "marblebot/motor/dc_motor.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>
#include <vector>

#include "marblebot/core/error.h"

namespace marblebot {
namespace {

constexpr double kDt = 0.01;

// Accuracy asked of the integrator: wheel angle error below 1e-4 rad per simulated second,
// wheel speeds within 1e-3 rad/s.
constexpr double kAngleErrorPerSecond = 1e-4;
constexpr double kSpeedError = 1e-3;

using Matrix7 = Eigen::Matrix<double, 7, 7>;
using Vector7 = Eigen::Matrix<double, 7, 1>;

// Exact propagator over dt for constant voltages: x = (i_l, w_l, phi_l, i_r, w_r, phi_r, 1),
// x' = M x with M = [A B u; 0 0], so x(t + dt) = exp(M dt) x(t). From the physics:
//   L di/dt = V - R i - Ke w,  J dw/dt = Kt i - b w,  dphi/dt = w.
Matrix7 exactPropagator(const MotorConfig& m, const MotorVoltages& v, double dt) {
  Matrix7 M = Matrix7::Zero();
  const double volts[2] = {v.left_v, v.right_v};
  for (int wheel = 0; wheel < 2; ++wheel) {
    const int i = 3 * wheel, w = i + 1, phi = i + 2;
    M(i, i) = -m.resistance_ohm / m.inductance_h;
    M(i, w) = -m.back_emf_v_s_per_rad / m.inductance_h;
    M(i, 6) = volts[wheel] / m.inductance_h;
    M(w, i) = m.torque_constant_nm_per_a / m.inertia_kg_m2;
    M(w, w) = -m.viscous_friction_nm_s / m.inertia_kg_m2;
    M(phi, w) = 1.0;
  }
  return (M * dt).exp();
}

Vector7 toVector(const WheelMotorState& s) {
  Vector7 x;
  x << s.current_left_a, s.omega_left_rad_s, s.angle_left_rad, s.current_right_a,
      s.omega_right_rad_s, s.angle_right_rad, 1.0;
  return x;
}

// Closed-form no-load speed for a constant voltage: Kt V / (Kt Ke + b R).
double steadySpeed(const MotorConfig& m, double volts) {
  return m.torque_constant_nm_per_a * volts /
         (m.torque_constant_nm_per_a * m.back_emf_v_s_per_rad +
          m.viscous_friction_nm_s * m.resistance_ohm);
}

void expectClose(const WheelMotorState& got, const Vector7& exact, double seconds,
                 const char* where) {
  EXPECT_NEAR(got.omega_left_rad_s, exact(1), kSpeedError) << where;
  EXPECT_NEAR(got.omega_right_rad_s, exact(4), kSpeedError) << where;
  EXPECT_NEAR(got.angle_left_rad, exact(2), kAngleErrorPerSecond * seconds) << where;
  EXPECT_NEAR(got.angle_right_rad, exact(5), kAngleErrorPerSecond * seconds) << where;
  // Currents: no budget was asked for; a loose bound still catches a wrong model.
  EXPECT_NEAR(got.current_left_a, exact(0), 0.05) << where;
  EXPECT_NEAR(got.current_right_a, exact(3), 0.05) << where;
}

TEST(MotorDerivative, MatchesHandComputation) {
  const MotorConfig m;  // R 1, L 0.002, Kt 0.5, Ke 0.5, J 0.05, b 0.01
  WheelMotorState s;
  s.current_left_a = 1.0;
  s.omega_left_rad_s = 2.0;
  s.angle_left_rad = 3.0;
  s.current_right_a = -0.5;
  s.omega_right_rad_s = 4.0;
  s.angle_right_rad = -7.0;
  const WheelMotorState d = motorDerivative(m, s, {6.0, -2.0});
  EXPECT_DOUBLE_EQ(d.current_left_a, 2000.0);    // (6 - 1 - 0.5*2) / 0.002
  EXPECT_DOUBLE_EQ(d.omega_left_rad_s, 9.6);     // (0.5*1 - 0.01*2) / 0.05
  EXPECT_DOUBLE_EQ(d.angle_left_rad, 2.0);       // w
  EXPECT_DOUBLE_EQ(d.current_right_a, -1750.0);  // (-2 + 0.5 - 0.5*4) / 0.002
  EXPECT_DOUBLE_EQ(d.omega_right_rad_s, -5.8);   // (0.5*(-0.5) - 0.01*4) / 0.05
  EXPECT_DOUBLE_EQ(d.angle_right_rad, 4.0);
}

TEST(MotorFormulas, SteadyStateVoltageAndTimeConstant) {
  const MotorConfig m;
  EXPECT_DOUBLE_EQ(steadyStateVoltage(m, 10.0), 5.2);  // 0.5*10 + 0.01*1*10/0.5
  EXPECT_DOUBLE_EQ(steadyStateVoltage(m, 0.0), 0.0);
  EXPECT_NEAR(mechanicalTimeConstant(m), 0.05 / 0.26, 1e-15);  // J R / (Kt Ke + b R)
  const MotorVoltages v = driverVoltages(m, 10.0, -100.0);
  EXPECT_DOUBLE_EQ(v.left_v, 5.2);
  EXPECT_DOUBLE_EQ(v.right_v, -12.0);  // clamped at the supply
  EXPECT_DOUBLE_EQ(driverVoltages(m, 1000.0, 0.0).left_v, 12.0);
}

TEST(MotorIntegrator, StepInputMatchesExactSolution) {
  const MotorConfig m;
  const MotorVoltages v{6.0, -3.0};
  MotorIntegrator motor(m);
  motor.setVoltages(v);
  const Matrix7 step = exactPropagator(m, v, kDt);
  Vector7 exact = toVector({});
  for (int k = 1; k <= 200; ++k) {
    motor.advance(kDt);
    exact = step * exact;
  }
  EXPECT_NEAR(motor.time(), 2.0, 1e-12);
  expectClose(motor.state(), exact, 2.0, "after 2 s of a step");
  EXPECT_EQ(motor.stats().reinitialisations, 1u);
  EXPECT_EQ(motor.stats().advances, 200u);
}

TEST(MotorIntegrator, VoltageChangesEvery70msMatchExactSolution) {
  const MotorConfig m;
  MotorIntegrator motor(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> target(-15.0, 15.0);  // rad/s, about 1.2 m/s wheels
  Vector7 exact = toVector({});
  Matrix7 step;
  const int ticks = 500;  // 5 s
  for (int k = 0; k < ticks; ++k) {
    if (k % 7 == 0) {
      const MotorVoltages v = driverVoltages(m, target(rng), target(rng));
      motor.setVoltages(v);
      step = exactPropagator(m, v, kDt);
    }
    const WheelMotorState& s = motor.advance(kDt);
    exact = step * exact;
    // Every tick, with the budget of the whole run so far.
    ASSERT_NEAR(s.omega_left_rad_s, exact(1), kSpeedError) << "tick " << k;
    ASSERT_NEAR(s.omega_right_rad_s, exact(4), kSpeedError) << "tick " << k;
  }
  expectClose(motor.state(), exact, ticks * kDt, "after 5 s of changes every 70 ms");
  EXPECT_EQ(motor.stats().reinitialisations, static_cast<std::uint64_t>((ticks + 6) / 7));
}

TEST(MotorIntegrator, ReachesAnalyticSteadyStateAfterTenTimeConstants) {
  const MotorConfig m;
  const double tau = mechanicalTimeConstant(m);
  const int ticks = static_cast<int>(std::ceil(10.0 * tau / kDt));
  {  // driverVoltages round trip: the voltage for a target speed reaches that speed.
    MotorIntegrator motor(m);
    motor.setVoltages(driverVoltages(m, 10.0, -4.0));
    for (int k = 0; k < ticks; ++k) motor.advance(kDt);
    // e^-10 of the initial 10 rad/s error is left after 10 time constants.
    EXPECT_NEAR(motor.state().omega_left_rad_s, 10.0, 1e-3);
    EXPECT_NEAR(motor.state().omega_right_rad_s, -4.0, 1e-3);
    // i = b w / Kt at rest; what is left of the slow mode adds J w' / Kt = J * 10 e^-10 /
    // (Kt tau), about 2.4e-4 A.
    EXPECT_NEAR(motor.state().current_left_a, m.viscous_friction_nm_s * 10.0 / 0.5, 5e-4);
  }
  {  // Clamped at the supply: the no-load top speed V Kt / (Kt Ke + b R).
    MotorIntegrator motor(m);
    const MotorVoltages v = driverVoltages(m, 1e3, -1e3);
    ASSERT_DOUBLE_EQ(v.left_v, m.supply_voltage_v);
    motor.setVoltages(v);
    for (int k = 0; k < ticks; ++k) motor.advance(kDt);
    const double top = 12.0 * 0.5 / (0.5 * 0.5 + 0.01 * 1.0);  // 23.08 rad/s
    EXPECT_NEAR(steadySpeed(m, 12.0), top, 1e-12);
    EXPECT_NEAR(motor.state().omega_left_rad_s, top, 1e-3 + 1e-4 * top);
    EXPECT_NEAR(motor.state().omega_right_rad_s, -top, 1e-3 + 1e-4 * top);
  }
}

TEST(MotorIntegrator, AtRestTheSolverIsSkippedAndTheStateStaysExactlyZero) {
  MotorIntegrator motor(MotorConfig{});
  for (int k = 0; k < 100; ++k) motor.advance(kDt);
  const WheelMotorState& s = motor.state();
  EXPECT_EQ(s.current_left_a, 0.0);
  EXPECT_EQ(s.omega_left_rad_s, 0.0);
  EXPECT_EQ(s.angle_left_rad, 0.0);
  EXPECT_EQ(s.current_right_a, 0.0);
  EXPECT_EQ(s.omega_right_rad_s, 0.0);
  EXPECT_EQ(s.angle_right_rad, 0.0);
  EXPECT_EQ(motor.stats().advances, 100u);
  EXPECT_EQ(motor.stats().skipped_at_rest, 100u);
  EXPECT_EQ(motor.stats().internal_steps, 0u);
  EXPECT_EQ(motor.stats().reinitialisations, 0u);
}

TEST(MotorIntegrator, AtASteadySpeedTheAnglesAdvanceByOmegaDt) {
  const MotorConfig m;
  const MotorVoltages v{6.0, -2.0};
  WheelMotorState equilibrium;
  equilibrium.omega_left_rad_s = steadySpeed(m, v.left_v);
  equilibrium.current_left_a =
      m.viscous_friction_nm_s * equilibrium.omega_left_rad_s / m.torque_constant_nm_per_a;
  equilibrium.omega_right_rad_s = steadySpeed(m, v.right_v);
  equilibrium.current_right_a =
      m.viscous_friction_nm_s * equilibrium.omega_right_rad_s / m.torque_constant_nm_per_a;
  equilibrium.angle_left_rad = 1.0;
  MotorIntegrator motor(m, equilibrium);
  motor.setVoltages(v);
  for (int k = 0; k < 50; ++k) motor.advance(kDt);
  EXPECT_EQ(motor.stats().skipped_at_rest, 50u);
  EXPECT_EQ(motor.stats().internal_steps, 0u);
  EXPECT_NEAR(motor.state().angle_left_rad, 1.0 + equilibrium.omega_left_rad_s * 0.5, 1e-12);
  EXPECT_NEAR(motor.state().angle_right_rad, equilibrium.omega_right_rad_s * 0.5, 1e-12);
  EXPECT_EQ(motor.state().omega_left_rad_s, equilibrium.omega_left_rad_s);
}

TEST(MotorIntegrator, LongConstantStretchEndsInSkippedTicks) {
  const MotorConfig m;
  const MotorVoltages v{6.0, 4.0};
  MotorIntegrator motor(m);
  motor.setVoltages(v);
  const Matrix7 step = exactPropagator(m, v, kDt);
  Vector7 exact = toVector({});
  for (int k = 0; k < 1000; ++k) {  // 10 s
    motor.advance(kDt);
    exact = step * exact;
  }
  EXPECT_GT(motor.stats().skipped_at_rest, 500u);  // the transient is over after a few s
  expectClose(motor.state(), exact, 10.0, "after 10 s of constant voltages");
}

TEST(MotorIntegrator, ReinitialisesOnlyWhenTheVoltagesChange) {
  MotorIntegrator motor(MotorConfig{});
  motor.setVoltages({3.0, 3.0});
  motor.advance(kDt);
  motor.setVoltages({3.0, 3.0});
  motor.advance(kDt);
  motor.advance(kDt);
  EXPECT_EQ(motor.stats().reinitialisations, 1u);
  const std::uint64_t steps = motor.stats().internal_steps;
  EXPECT_GT(steps, 0u);
  EXPECT_GE(motor.stats().rhs_evaluations, steps);
  motor.setVoltages({3.0, -3.0});
  motor.advance(kDt);
  EXPECT_EQ(motor.stats().reinitialisations, 2u);
  EXPECT_GT(motor.stats().internal_steps, steps);  // accumulated across the re-init
}

TEST(MotorIntegrator, ManySmallAdvancesEqualOneLongIntegration) {
  const MotorConfig m;
  const MotorVoltages v{8.0, -5.0};
  MotorIntegrator small(m), large(m);
  small.setVoltages(v);
  large.setVoltages(v);
  for (int k = 0; k < 100; ++k) small.advance(kDt);
  large.advance(1.0);
  EXPECT_NEAR(small.time(), large.time(), 1e-12);
  EXPECT_NEAR(small.state().omega_left_rad_s, large.state().omega_left_rad_s, kSpeedError);
  EXPECT_NEAR(small.state().omega_right_rad_s, large.state().omega_right_rad_s, kSpeedError);
  EXPECT_NEAR(small.state().angle_left_rad, large.state().angle_left_rad, kAngleErrorPerSecond);
  EXPECT_NEAR(small.state().angle_right_rad, large.state().angle_right_rad, kAngleErrorPerSecond);
  // And both agree with the exact solution.
  const Vector7 exact = exactPropagator(m, v, 1.0) * toVector({});
  expectClose(large.state(), exact, 1.0, "one 1 s advance");
}

TEST(MotorIntegrator, ResetStateReplacesTheStateAndContinuesFromIt) {
  const MotorConfig m;
  const MotorVoltages v{5.0, 5.0};
  MotorIntegrator motor(m);
  motor.setVoltages(v);
  for (int k = 0; k < 30; ++k) motor.advance(kDt);
  WheelMotorState stalled = motor.state();
  stalled.omega_left_rad_s = 0.0;  // e.g. the left wheel hit something
  stalled.current_left_a = 0.0;
  motor.resetState(stalled);
  EXPECT_EQ(motor.state().omega_left_rad_s, 0.0);
  const std::uint64_t reinits = motor.stats().reinitialisations;
  Vector7 exact = toVector(stalled);
  const Matrix7 step = exactPropagator(m, v, kDt);
  for (int k = 0; k < 50; ++k) {
    motor.advance(kDt);
    exact = step * exact;
  }
  EXPECT_EQ(motor.stats().reinitialisations, reinits + 1);
  expectClose(motor.state(), exact, 0.5, "after a reset");
}

TEST(MotorIntegrator, MovedIntegratorContinues) {
  const MotorConfig m;
  MotorIntegrator a(m), reference(m);
  a.setVoltages({4.0, 2.0});
  reference.setVoltages({4.0, 2.0});
  for (int k = 0; k < 10; ++k) {
    a.advance(kDt);
    reference.advance(kDt);
  }
  MotorIntegrator b(std::move(a));
  MotorIntegrator c(m);
  c = std::move(b);
  for (int k = 0; k < 10; ++k) {
    c.advance(kDt);
    reference.advance(kDt);
  }
  EXPECT_EQ(c.state().omega_left_rad_s, reference.state().omega_left_rad_s);
  EXPECT_EQ(c.state().angle_right_rad, reference.state().angle_right_rad);
  EXPECT_EQ(c.stats().advances, 20u);
}

TEST(MotorIntegrator, BadDtIsAnInternalError) {
  MotorIntegrator motor(MotorConfig{});
  EXPECT_THROW(motor.advance(0.0), InternalError);
  EXPECT_THROW(motor.advance(-0.01), InternalError);
  EXPECT_THROW(motor.advance(std::nan("")), InternalError);
  EXPECT_THROW(motor.advance(INFINITY), InternalError);
}

TEST(MotorIntegrator, SolverFailureIsARunErrorWithTheFlag) {
  MotorConfig m;
  m.relative_tolerance = -1.0;  // CVODE rejects it (CV_ILL_INPUT)
  try {
    MotorIntegrator motor(m);
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("CV_ILL_INPUT"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace marblebot
