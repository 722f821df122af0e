// Switching the potential well of a bistable sleigh (Ch. 8.2.4), for any model with ShapeWells
// (kresling: alpha; compliant: phi):
//   while |s - s_d| > e (or |s_dot| > e_rate, our addition, see goal.h):
//                         tau = -K_p (s - s_d) - K_d s_dot        (PD on the shape angle s)
//   then:                 tau = the periodic input `resume`, phased from the switch time.
// The text switches the periodic input off for the transition and back on after it; the switch
// is checked at every Update (tick), where the law changes discontinuously.
#pragma once

#include "sleigh/control/controller.h"

namespace sleigh::control {

class WellSwitchController final : public Controller {
 public:
  WellSwitchController(const models::Wells& wells, const WellGoal& goal, double t0);
  double Torque(double t, const double* x) const override;
  bool Update(double t, const double* x) override;
  ControllerStatus Status() const override;
  // PD again from t, towards the same well with the same gains.
  std::unique_ptr<Controller> Restart(double t) const override;

 private:
  models::Wells wells_;
  WellGoal goal_;
  double target_;
  double t0_;
  bool switched_ = false;
  double t_switch_ = kUnset;
  double shape_ = kUnset;
};

}  // namespace sleigh::control
