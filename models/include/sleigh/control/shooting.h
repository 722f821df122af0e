// Speed goals for every periodically driven model, beyond the dissertation (whose harmonic
// balance exists only for the viscous sleigh).
//
// Periodic orbit by shooting: with gauge symmetry the reduced state z = (shape, velocities)
// evolves independently of the pose, so a forced limit cycle is a fixed point of the period
// map z -> Phi_T(z) (CVODE over one forcing period from pose 0). We settle a transient first,
// then solve Phi_T(z) - z = 0 with KINSOL (difference-quotient Jacobian, one period per column).
// From the orbit: the phase-independent speed of the period-averaged position (period_meter.h)
// and the mean turn rate. A speed goal (forward, > 0) searches the amplitude A of
// tau = A sin|cos(Omega t) upwards from a small amplitude until the signed speed brackets the
// target (a model may back first and go forward only at larger amplitudes, like the compliant
// sleigh in its closed well), then refines with the Illinois (regula falsi) method. If the
// forward speed peaks below the target the goal is refused with the peak.
#pragma once

#include <vector>

#include "sleigh/control/controller.h"
#include "sleigh/control/harmonic_balance.h"
#include "sleigh/control/period_meter.h"
#include "sleigh/control/speed_heading.h"
#include "sleigh/sim/integrator.h"

namespace sleigh::control {

struct PeriodicOrbit {
  std::vector<double> z;   // reduced state at forcing phase 0: x[3..nx)
  double speed = 0.0;      // [m/s] phase-independent speed of the averaged position, signed:
                           // + forward along the mean heading, - backward
  double turn_rate = 0.0;  // [rad/s] mean heading change per second (0: straight on average)
  SolveReport report;
};

// The periodic orbit of `model` under `torque`, from `guess` (full state, size nx; its pose is
// ignored). transient_periods are simulated before Newton.
PeriodicOrbit FindPeriodicOrbit(const models::Model& model, const PeriodicTorque& torque,
                                const std::vector<double>& guess, int transient_periods = 40);

struct ShootingSpeedPlan {
  double A = 0.0;
  PeriodicOrbit orbit;
  double log_slope = 2.0;  // d ln v / d ln A near the answer (for the outer loop)
  SolveReport report;
};

// Amplitude for average speed `speed` at `Omega`. Throws ParameterError for speed <= 0 or
// Omega <= 0; reports failure (no periodic response, speed beyond the branch's reach).
ShootingSpeedPlan SolveSpeedByShooting(const models::Model& model, double speed, double Omega,
                                       Wave wave = Wave::kSin);

// Open-loop periodic torque with the shooting plan's amplitude and the outer speed loop
// (A <- A (1 - g e_v / log_slope) once per period). Speed only: no heading law.
class ShootingSpeedController final : public Controller {
 public:
  ShootingSpeedController(const models::Model& model, const SpeedHeadingGoal& goal, double t0,
                          OuterLoop loop = {});
  double Torque(double t, const double* x) const override;
  bool Update(double t, const double* x) override;
  ControllerStatus Status() const override;
  // The controller as planned, without solving again: the plan's amplitude, a fresh period
  // meter, the forcing phase still counting from the t0 the goal was set at (t is not used).
  std::unique_ptr<Controller> Restart(double t) const override;

 private:
  // The controller right after planning: A = plan.A, nothing measured yet.
  ShootingSpeedController(const SpeedHeadingGoal& goal, double t0, OuterLoop loop,
                          ShootingSpeedPlan plan);

  SpeedHeadingGoal goal_;
  double t0_;
  OuterLoop loop_;
  ShootingSpeedPlan plan_;
  double A_;
  PeriodMeter meter_;
};

}  // namespace sleigh::control
