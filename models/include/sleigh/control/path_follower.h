// Vector-pursuit path following for the viscous sleigh (4.1.1) with Chapter 4's plan.
//
//   tau = tau0 + A cos(Omega (t - t0)) + K sin(theta - theta_r),
//   theta_r = angle of the line from the contact point P = C - b X_b to the goal point,
// goal point: (1) the path point closest to P, (2) from there the first path point at distance
// L from P, (3) moved by delta(t mod T) along the path's left normal Y_p at that point, where
// delta is the lateral offset of P from its mean path on the planned limit cycle (so that on the
// ideal cycle theta_r stays constant and the harmonic balance holds). The text writes
// delta(mod(t, 2 pi)), i.e. T = 2 pi for its Omega = 1.
// Plan: (tau0, A) from SolveTracking with omega0 = 0 on lines and polylines and
// omega0 = +-v/R on circles (+ counter-clockwise).
//
// Two plans. kDissertation is the text's: the phase convention of (4.7). kImproved (default)
// prescribes the mean of theta - theta_r: 0 on lines, and on circles the pursuit's geometric
// lag -+asin(L / 2R) (a goal point L ahead on a circle is seen asin(L/2R) inside the tangent),
// so the plan's tau0 matches the closed loop's steady state.
// Outer loop (on by default, not in the text): once per forcing period the phase-independent
// speed and, on circles, the mean radius of the centre of mass correct the commanded speed and
// the radius the pursuit aims at (integral action); the plan is then solved again.
// End of a waypoint path: when the closest point passes the last vertex the controller reports
// `finished`; PathEnd::kStop then switches the propulsion off and damps the spin (tau = -alpha
// omega: without it this sleigh, which has no rotational friction, keeps circling about P while
// friction stops u), kHoldHeading keeps the plan and pursues the last segment's extension.
#pragma once

#include <vector>

#include "sleigh/control/controller.h"
#include "sleigh/control/harmonic_balance.h"
#include "sleigh/control/path.h"
#include "sleigh/control/period_meter.h"
#include "sleigh/control/speed_heading.h"

namespace sleigh::control {

enum class PlanKind { kDissertation, kImproved };

struct PathFollowerOptions {
  PlanKind plan = PlanKind::kImproved;
  OuterLoop loop;  // speed (and radius on circles) correction
};

class PathFollower final : public Controller {
 public:
  // Throws ParameterError for invalid goals or an unplannable speed.
  PathFollower(const models::ViscousParams& p, const PathGoal& goal, double t0,
               PathFollowerOptions options = {});
  double Torque(double t, const double* x) const override;
  bool Update(double t, const double* x) override;
  ControllerStatus Status() const override;
  // Planned again at t from the goal as given (the outer loop's corrections are dropped).
  std::unique_ptr<Controller> Restart(double t) const override;

  // Lateral offset delta(phase) of P on the planned cycle [m], for tests and tools.
  double Delta(double t) const;

 private:
  bool Plan(double v_cmd, double radius_cmd);
  PathPoint ClosestTo(double px, double py) const;

  models::ViscousParams p_;
  PathGoal goal_;
  double t0_;
  PathFollowerOptions options_;
  PathGeometry path_;   // as given
  PathGeometry aimed_;  // what the pursuit follows (circle radius corrected by the outer loop)
  bool circle_;
  double sense_ = 1.0;  // +1 counter-clockwise or straight, -1 clockwise
  TrackingPlan plan_;
  double v_cmd_, radius_cmd_;
  std::vector<double> delta_;  // lateral offset table over one period
  // progress
  bool started_ = false;
  double s_hint_ = 0.0;
  bool finished_ = false;
  PeriodMeter meter_;
  double cross_track_ = kUnset, mean_radius_ = kUnset, heading_error_ = kUnset;
  std::string message_;
};

}  // namespace sleigh::control
