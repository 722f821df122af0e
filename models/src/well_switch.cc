#include "sleigh/control/well_switch.h"

#include <cmath>

namespace sleigh::control {

WellSwitchController::WellSwitchController(const models::Wells& wells, const WellGoal& goal,
                                           double t0)
    : wells_(wells), goal_(goal), target_(goal.well == 0 ? wells.lower : wells.upper), t0_(t0) {}

double WellSwitchController::Torque(double t, const double* x) const {
  if (switched_) return goal_.resume(t - t_switch_);
  return -goal_.Kp * (x[wells_.shape_index] - target_) - goal_.Kd * x[wells_.rate_index];
}

bool WellSwitchController::Update(double t, const double* x) {
  shape_ = x[wells_.shape_index];
  const double rate_tolerance =
      IsSet(goal_.rate_tolerance) ? goal_.rate_tolerance : goal_.tolerance;
  if (switched_ || std::abs(shape_ - target_) >= goal_.tolerance ||
      std::abs(x[wells_.rate_index]) >= rate_tolerance)
    return false;
  switched_ = true;
  t_switch_ = t;
  return true;
}

std::unique_ptr<Controller> WellSwitchController::Restart(double t) const {
  return std::make_unique<WellSwitchController>(wells_, goal_, t);
}

ControllerStatus WellSwitchController::Status() const {
  ControllerStatus s;
  s.kind = "well";
  s.method = "pd_then_periodic";
  s.solved = true;
  s.converged = switched_;
  s.A = switched_ ? goal_.resume.A : 0.0;
  s.Omega = goal_.resume.Omega;
  s.tau0 = switched_ ? goal_.resume.tau0 : 0.0;
  s.plan = {{"target", target_},
            {"shape", shape_},
            {"well", double(goal_.well)},
            {"switch_time", t_switch_},
            {"elapsed", std::isnan(t_switch_) ? kUnset : t_switch_ - t0_}};
  s.message = switched_ ? "in the target well; periodic input resumed" : "switching wells (PD)";
  return s;
}

}  // namespace sleigh::control
