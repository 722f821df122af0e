// Speed and heading control of the viscous sleigh with one periodic torque.
//
// Proportional law (4.4) (Ch. 4, after [46]):
//   tau = tau0 + A cos(Omega (t - t0)) + K sin(theta - theta_r),
// with (tau0, A) from Chapter 4's harmonic balance for the speed and K (harmonic_balance.h; the
// plan puts the mean heading on theta_r, so tau0 = 0 on a line). Without a heading, K = 0.
// Integral law (3.11)-(3.12) (Ch. 3):
//   tau = A sin(Omega (t - t0)) + tau_I,  tau_I = -K_I int_{t-T}^{t} (theta - theta_r) dt,
// with A from the speed inverse (3.6) + (3.10). The moving-window integral is evaluated from the
// Update samples (trapezoid); between two updates tau_I ramps linearly from its current value to
// the new one over one update interval, so the torque stays continuous (no integrator restart
// every tick) and lags the window by one interval. The
// text gives no K_I; the default m b u_c / (2 T^2) is derived in the constructor (K_I = 0.05
// already oscillates for Fig. 3.1's sleigh at 0.2 m/s).
// Outer speed loop (not in the text, on by default): once per forcing period the measured
// phase-independent speed (period_meter.h) corrects the commanded speed of the plan,
//   v_cmd <- v_cmd - g (v_bar - v_d),
// and the plan is solved again; this removes the few-percent bias of the open plan.
#pragma once

#include <deque>

#include "sleigh/control/controller.h"
#include "sleigh/control/harmonic_balance.h"
#include "sleigh/control/period_meter.h"

namespace sleigh::control {

struct OuterLoop {
  bool enabled = true;
  double gain = 0.5;          // g: fraction of the measured error corrected per period
  int warmup_periods = 3;     // periods before the first correction (transient)
  double max_relative = 0.5;  // |v_cmd / v_d - 1| bound
};

class SpeedHeadingController final : public Controller {
 public:
  // Throws ParameterError when the goal is invalid or the speed cannot be planned.
  SpeedHeadingController(const models::ViscousParams& p, const SpeedHeadingGoal& goal, double t0,
                         OuterLoop loop = {});
  double Torque(double t, const double* x) const override;
  bool Update(double t, const double* x) override;
  ControllerStatus Status() const override;
  // Solved again at t from the goal (cold, as the constructor does).
  std::unique_ptr<Controller> Restart(double t) const override;

 private:
  bool Plan(double v_cmd);  // false (plan unchanged) when the solve fails

  models::ViscousParams p_;
  SpeedHeadingGoal goal_;
  double t0_, K_;
  OuterLoop loop_;
  double v_cmd_;
  TrackingPlan proportional_;  // kProportional
  SpeedSolution integral_;     // kIntegral
  // tau_I(t): a ramp from tau_I_from_ at t_from_ to tau_I_to_ at t_to_, then held.
  double TauI(double t) const;
  double tau_I_from_ = 0.0, tau_I_to_ = 0.0, t_from_ = 0.0, t_to_ = 0.0;
  double last_update_ = kUnset;
  std::deque<std::pair<double, double>> window_;  // (t, theta - theta_r) over the last period
  PeriodMeter meter_;
  std::string message_;
};

}  // namespace sleigh::control
