#include "sleigh/control/speed_heading.h"

#include <cmath>

namespace sleigh::control {
namespace {
constexpr double kPi = 3.14159265358979323846;
double Wrap(double a) { return std::remainder(a, 2.0 * kPi); }
}  // namespace

SpeedHeadingController::SpeedHeadingController(const models::ViscousParams& p,
                                               const SpeedHeadingGoal& goal, double t0,
                                               OuterLoop loop)
    : p_(p),
      goal_(goal),
      t0_(t0),
      loop_(loop),
      v_cmd_(goal.speed),
      meter_(t0, 2.0 * kPi / goal.Omega) {
  const bool heading = IsSet(goal_.heading);
  K_ = heading && IsSet(goal_.gain)
           ? goal_.gain
           : (heading && goal_.law == HeadingLaw::kProportional ? -1.0 : 0.0);
  if (!Plan(v_cmd_)) throw models::ParameterError("speed", message_);
  if (heading && goal_.law == HeadingLaw::kIntegral && !IsSet(goal_.gain)) {
    // The mean heading answers a constant tau_I with rate tau_I / (m b u_c); the moving window
    // adds a delay of about T/2. K_I = m b u_c / (2 T^2) makes the period-averaged error decay
    // with a time constant of two periods, a quarter of the delay's stability limit.
    const double T = meter_.period();
    K_ = p_.m * p_.b * integral_.cycle.u_c / (2.0 * T * T);
  }
}

bool SpeedHeadingController::Plan(double v_cmd) {
  if (goal_.law == HeadingLaw::kProportional) {
    const bool warm = proportional_.report.converged;
    TrackingPlan plan =
        SolveTracking(p_, v_cmd, goal_.Omega, K_, 0.0, SineExpansion::kCubic,
                      HeadingPhase::MeanOffset(0.0), warm ? &proportional_ : nullptr);
    if (!plan.report.converged) {
      message_ = plan.report.message;
      return false;
    }
    proportional_ = plan;
  } else {
    SpeedSolution plan =
        SolveSpeed(p_, v_cmd, goal_.Omega, integral_.report.converged ? &integral_ : nullptr);
    if (!plan.report.converged) {
      message_ = plan.report.message;
      return false;
    }
    integral_ = plan;
  }
  v_cmd_ = v_cmd;
  return true;
}

double SpeedHeadingController::Torque(double t, const double* x) const {
  const double phase = goal_.Omega * (t - t0_);
  if (goal_.law == HeadingLaw::kProportional) {
    const double feedback = K_ != 0.0 ? K_ * std::sin(x[2] - goal_.heading) : 0.0;
    return proportional_.tau0 + proportional_.A * std::cos(phase) + feedback;
  }
  return integral_.A * std::sin(phase) + TauI(t);
}

double SpeedHeadingController::TauI(double t) const {
  if (!(t_to_ > t_from_) || t >= t_to_) return tau_I_to_;
  if (t <= t_from_) return tau_I_from_;
  return tau_I_from_ + (tau_I_to_ - tau_I_from_) * (t - t_from_) / (t_to_ - t_from_);
}

bool SpeedHeadingController::Update(double t, const double* x) {
  bool changed = false;
  if (goal_.law == HeadingLaw::kIntegral && IsSet(goal_.heading)) {
    // tau_I = -K_I int_{t-T}^{t} (theta - theta_r) dt over the samples of the last period.
    window_.emplace_back(t, Wrap(x[2] - goal_.heading));
    const double T = meter_.period();
    while (window_.size() > 2 && window_[1].first <= t - T) window_.pop_front();
    double integral = 0.0;
    for (size_t i = 1; i < window_.size(); ++i)
      integral += 0.5 * (window_[i].first - window_[i - 1].first) *
                  (window_[i].second + window_[i - 1].second);
    // Ramp to the new value over one update interval, starting from the value applied now.
    const double interval = IsSet(last_update_) && t > last_update_ ? t - last_update_ : 0.0;
    tau_I_from_ = TauI(t);
    tau_I_to_ = -K_ * integral;
    t_from_ = t;
    t_to_ = t + interval;
  }
  last_update_ = t;
  if (meter_.Add(t, x[0], x[1], x[2]) && loop_.enabled &&
      meter_.completed() >= loop_.warmup_periods) {
    const double v = meter_.Speed();
    if (std::isfinite(v)) {
      double next = v_cmd_ - loop_.gain * (v - goal_.speed);
      next = std::clamp(next, goal_.speed * (1.0 - loop_.max_relative),
                        goal_.speed * (1.0 + loop_.max_relative));
      changed = Plan(next);
    }
  }
  return changed;
}

std::unique_ptr<Controller> SpeedHeadingController::Restart(double t) const {
  return std::make_unique<SpeedHeadingController>(p_, goal_, t, loop_);
}

ControllerStatus SpeedHeadingController::Status() const {
  ControllerStatus s;
  s.kind = "speed_heading";
  s.solved = true;
  s.Omega = goal_.Omega;
  if (goal_.law == HeadingLaw::kProportional) {
    s.method = "harmonic_balance_ch4";
    s.A = proportional_.A;
    s.tau0 = proportional_.tau0;
    const CosCycle& c = proportional_.cycle;
    s.plan = {{"u0", c.u0},     {"A_u1", c.A_u1}, {"B_u1", c.B_u1}, {"A_u2", c.A_u2},
              {"B_u2", c.B_u2}, {"A_w1", c.A_w1}, {"B_w1", c.B_w1}, {"A_w2", c.A_w2},
              {"B_w2", c.B_w2}, {"K", K_},        {"v_cmd", v_cmd_}};
  } else {
    s.method = "harmonic_balance_ch3";
    s.A = integral_.A;
    s.tau0 = tau_I_to_;
    const SinCycle& c = integral_.cycle;
    s.plan = {{"u_c", c.u_c}, {"A_u", c.A_u}, {"B_u", c.B_u},       {"A_w", c.A_w},
              {"B_w", c.B_w}, {"K_I", K_},    {"tau_I", tau_I_to_}, {"v_cmd", v_cmd_}};
  }
  s.message = message_;
  s.measured_speed = meter_.Speed();
  if (meter_.completed() > 0) s.mean_heading = meter_.last().mean_theta;
  if (std::isfinite(s.measured_speed))
    s.speed_error = (s.measured_speed - goal_.speed) / goal_.speed;
  if (IsSet(goal_.heading) && meter_.completed() > 0)
    s.heading_error = Wrap(meter_.last().mean_theta - goal_.heading);
  s.converged = std::isfinite(s.speed_error) && std::abs(s.speed_error) < 0.02 &&
                (!IsSet(goal_.heading) || std::abs(s.heading_error) < 0.05);
  return s;
}

}  // namespace sleigh::control
