#include "sleigh/control/path_follower.h"

#include <algorithm>
#include <cmath>

namespace sleigh::control {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kDeltaSamples = 256;
double Wrap(double a) { return std::remainder(a, 2.0 * kPi); }
}  // namespace

PathFollower::PathFollower(const models::ViscousParams& p, const PathGoal& goal, double t0,
                           PathFollowerOptions options)
    : p_(p),
      goal_(goal),
      t0_(t0),
      options_(options),
      path_(goal.path),
      aimed_(goal.path),
      circle_(std::holds_alternative<CirclePath>(goal.path)),
      v_cmd_(goal.speed),
      radius_cmd_(circle_ ? std::get<CirclePath>(goal.path).radius : 0.0),
      meter_(t0, 2.0 * kPi / goal.Omega) {
  if (circle_) {
    sense_ = std::get<CirclePath>(goal.path).clockwise ? -1.0 : 1.0;
    meter_.SetCentre(path_.cx(), path_.cy());
  }
  if (!Plan(v_cmd_, radius_cmd_)) throw models::ParameterError("speed", message_);
}

bool PathFollower::Plan(double v_cmd, double radius_cmd) {
  const double omega0 = circle_ ? sense_ * v_cmd / radius_cmd : 0.0;
  HeadingPhase phase = HeadingPhase::Dissertation();
  if (options_.plan == PlanKind::kImproved) {
    const double lag =
        circle_ ? std::asin(std::min(1.0, goal_.lookahead / (2.0 * radius_cmd))) : 0.0;
    phase = HeadingPhase::MeanOffset(-sense_ * lag);
  }
  TrackingPlan plan =
      SolveTracking(p_, v_cmd, goal_.Omega, goal_.gain, omega0, SineExpansion::kCubic, phase,
                    plan_.report.converged ? &plan_ : nullptr);
  if (!plan.report.converged) {
    message_ = plan.report.message;
    return false;
  }
  plan_ = plan;
  v_cmd_ = v_cmd;
  radius_cmd_ = radius_cmd;
  if (circle_) aimed_ = path_.WithRadius(radius_cmd);
  // delta(t): lateral drift of P relative to the mean heading, u sin(theta - theta_bar), with
  // theta - theta_bar = the cycle's oscillating heading; integrated and centred.
  const double T = 2.0 * kPi / goal_.Omega, h = T / kDeltaSamples;
  delta_.assign(kDeltaSamples + 1, 0.0);
  // Heading(t) - omega0 t is the oscillating heading plus a constant; removing its mean leaves
  // theta - theta_bar.
  double osc_mean = 0.0;
  for (int j = 0; j < kDeltaSamples; ++j)
    osc_mean += plan_.cycle.Heading(j * h, goal_.Omega) - plan_.cycle.omega0 * j * h;
  osc_mean /= kDeltaSamples;
  auto rate = [&](double t) {
    const double osc = plan_.cycle.Heading(t, goal_.Omega) - plan_.cycle.omega0 * t - osc_mean;
    return plan_.cycle.u(t, goal_.Omega) * std::sin(osc);
  };
  for (int j = 1; j <= kDeltaSamples; ++j)
    delta_[j] = delta_[j - 1] + 0.5 * h * (rate((j - 1) * h) + rate(j * h));
  double mean = 0.0;
  for (int j = 0; j < kDeltaSamples; ++j) mean += 0.5 * (delta_[j] + delta_[j + 1]);
  mean /= kDeltaSamples;
  for (double& d : delta_) d -= mean;
  return true;
}

double PathFollower::Delta(double t) const {
  const double T = 2.0 * kPi / goal_.Omega;
  double phase = std::fmod(t - t0_, T);
  if (phase < 0.0) phase += T;
  const double f = phase / T * kDeltaSamples;
  const int j = std::min(kDeltaSamples - 1, static_cast<int>(f));
  return delta_[j] + (f - j) * (delta_[j + 1] - delta_[j]);
}

PathPoint PathFollower::ClosestTo(double px, double py) const {
  const double window = started_ ? 4.0 * goal_.lookahead : 1e300;
  return aimed_.Closest(px, py, s_hint_, window);
}

double PathFollower::Torque(double t, const double* x) const {
  // Stopped: no propulsion; damp the remaining spin (the sleigh has no rotational friction and
  // would otherwise keep circling about P) with a 1 s time constant: alpha w_dot = -alpha w.
  if (finished_ && goal_.end == PathEnd::kStop) return -(p_.I + p_.m * p_.b * p_.b) * x[4];
  const double c = std::cos(x[2]), s = std::sin(x[2]);
  const double px = x[0] - p_.b * c, py = x[1] - p_.b * s;  // contact point P
  const PathPoint closest = ClosestTo(px, py);
  const PathPoint ahead = aimed_.Lookahead(px, py, closest, goal_.lookahead);
  const double delta = Delta(t);
  const double gx = ahead.x - delta * std::sin(ahead.heading);
  const double gy = ahead.y + delta * std::cos(ahead.heading);
  const double theta_r = std::atan2(gy - py, gx - px);
  return plan_.tau0 + plan_.A * std::cos(goal_.Omega * (t - t0_)) +
         goal_.gain * std::sin(x[2] - theta_r);
}

bool PathFollower::Update(double t, const double* x) {
  const double px = x[0] - p_.b * std::cos(x[2]), py = x[1] - p_.b * std::sin(x[2]);
  const PathPoint closest = ClosestTo(px, py);
  s_hint_ = closest.s;
  started_ = true;
  bool changed = false;
  if (path_.bounded() && !finished_ && closest.s >= path_.length()) {
    finished_ = true;
    message_ = "end of path reached";
    changed = goal_.end == PathEnd::kStop;
  }
  if (!meter_.Add(t, x[0], x[1], x[2])) return changed;

  // Per-period tracking errors of the centre of mass's mean position.
  const PeriodWindow& w = meter_.last();
  const PathPoint at = path_.Closest(w.mean_x, w.mean_y, s_hint_, 1e300);
  if (circle_) {
    mean_radius_ = w.mean_radius;
    cross_track_ = sense_ * (path_.radius() - w.mean_radius);  // + = left of travel
  } else {
    cross_track_ = PathGeometry::CrossTrack(at, w.mean_x, w.mean_y);
  }
  heading_error_ = Wrap(w.mean_theta - at.heading);
  const double v = meter_.Speed();
  const OuterLoop& loop = options_.loop;
  const bool on_path = std::abs(cross_track_) < goal_.lookahead;
  if (loop.enabled && !finished_ && on_path && std::isfinite(v) &&
      meter_.completed() >= loop.warmup_periods) {
    const double lo = 1.0 - loop.max_relative, hi = 1.0 + loop.max_relative;
    const double v_next =
        std::clamp(v_cmd_ - loop.gain * (v - goal_.speed), lo * goal_.speed, hi * goal_.speed);
    double r_next = radius_cmd_;
    if (circle_) {
      const double R = path_.radius();
      r_next = std::clamp(radius_cmd_ - loop.gain * (mean_radius_ - R), lo * R, hi * R);
    }
    changed = Plan(v_next, r_next) || changed;
  }
  return changed;
}

std::unique_ptr<Controller> PathFollower::Restart(double t) const {
  return std::make_unique<PathFollower>(p_, goal_, t, options_);
}

ControllerStatus PathFollower::Status() const {
  ControllerStatus s;
  s.kind = "path";
  s.method = options_.plan == PlanKind::kImproved ? "harmonic_balance_ch4_pursuit"
                                                  : "harmonic_balance_ch4_pursuit_dissertation";
  s.solved = true;
  s.finished = finished_;
  s.message = message_;
  s.A = finished_ && goal_.end == PathEnd::kStop ? 0.0 : plan_.A;
  s.tau0 = finished_ && goal_.end == PathEnd::kStop ? 0.0 : plan_.tau0;
  s.Omega = goal_.Omega;
  const CosCycle& c = plan_.cycle;
  s.plan = {{"u0", c.u0},     {"omega0", c.omega0}, {"A_u1", c.A_u1},  {"B_u1", c.B_u1},
            {"A_u2", c.A_u2}, {"B_u2", c.B_u2},     {"A_w1", c.A_w1},  {"B_w1", c.B_w1},
            {"A_w2", c.A_w2}, {"B_w2", c.B_w2},     {"v_cmd", v_cmd_}, {"progress", s_hint_}};
  if (circle_) {
    s.plan.push_back({"radius_cmd", radius_cmd_});
    s.plan.push_back({"mean_radius", mean_radius_});
  }
  s.measured_speed = meter_.Speed();
  if (meter_.completed() > 0) s.mean_heading = meter_.last().mean_theta;
  if (std::isfinite(s.measured_speed))
    s.speed_error = (s.measured_speed - goal_.speed) / goal_.speed;
  s.plan.push_back({"chord_speed_4_8", meter_.ChordSpeed()});
  s.cross_track = cross_track_;
  s.heading_error = heading_error_;
  s.converged = std::isfinite(s.speed_error) && std::abs(s.speed_error) < 0.02 &&
                std::isfinite(cross_track_) && std::abs(cross_track_) < 0.1 * goal_.lookahead;
  return s;
}

}  // namespace sleigh::control
