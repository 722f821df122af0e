#include "sleigh/control/period_meter.h"

#include <limits>

namespace sleigh::control {

void PeriodMeter::Accumulate(const Sample& a, const Sample& b) {
  const double dt = b.t - a.t;
  const auto r = [this](const Sample& p) {
    return has_centre_ ? std::hypot(p.x - cx_, p.y - cy_) : 0.0;
  };
  weight_ += dt;
  sx_ += 0.5 * dt * (a.x + b.x);
  sy_ += 0.5 * dt * (a.y + b.y);
  stheta_ += 0.5 * dt * (a.theta + b.theta);
  sradius_ += 0.5 * dt * (r(a) + r(b));
}

void PeriodMeter::Close() {
  if (weight_ > 0.0 && !partial_) {
    previous_ = last_;
    last_.index = index_;
    last_.mean_x = sx_ / weight_;
    last_.mean_y = sy_ / weight_;
    last_.mean_theta = stheta_ / weight_;
    last_.mean_radius = sradius_ / weight_;
    last_.start_x = start_.x;
    last_.start_y = start_.y;
    ++completed_;
  }
  weight_ = sx_ = sy_ = stheta_ = sradius_ = 0.0;
  partial_ = false;
}

bool PeriodMeter::Add(double t, double x, double y, double theta) {
  const Sample now{t, x, y, theta};
  if (t < t0_) return false;
  if (!have_prev_) {
    have_prev_ = true;
    prev_ = start_ = now;
    index_ = static_cast<int>(std::floor((t - t0_) / period_));
    partial_ = t - (t0_ + index_ * period_) > 1e-9 * period_;
    return false;
  }
  bool completed = false;
  // Split the segment at every window boundary it crosses, interpolating linearly.
  Sample from = prev_;
  while (t >= t0_ + (index_ + 1) * period_) {
    const double tb = t0_ + (index_ + 1) * period_;
    const double f = (tb - from.t) / (t - from.t);
    const Sample boundary{tb, from.x + f * (x - from.x), from.y + f * (y - from.y),
                          from.theta + f * (theta - from.theta)};
    Accumulate(from, boundary);
    Close();
    completed = true;
    ++index_;
    start_ = from = boundary;
  }
  Accumulate(from, now);
  prev_ = now;
  return completed;
}

double PeriodMeter::Speed() const {
  if (completed_ < 2) return std::numeric_limits<double>::quiet_NaN();
  const double chord = std::hypot(last_.mean_x - previous_.mean_x, last_.mean_y - previous_.mean_y);
  const double half = 0.5 * (last_.mean_theta - previous_.mean_theta);
  const double arc_over_chord = std::abs(half) < 1e-9 ? 1.0 : half / std::sin(half);
  return chord * arc_over_chord / period_;
}

double PeriodMeter::SignedSpeed() const {
  const double v = Speed();
  if (!std::isfinite(v)) return v;
  const double heading = 0.5 * (last_.mean_theta + previous_.mean_theta);
  const double along = (last_.mean_x - previous_.mean_x) * std::cos(heading) +
                       (last_.mean_y - previous_.mean_y) * std::sin(heading);
  return along >= 0.0 ? v : -v;
}

double PeriodMeter::ChordSpeed() const {
  if (completed_ < 2) return std::numeric_limits<double>::quiet_NaN();
  return std::hypot(last_.start_x - previous_.start_x, last_.start_y - previous_.start_y) / period_;
}

double PeriodMeter::HeadingRate() const {
  if (completed_ < 2) return std::numeric_limits<double>::quiet_NaN();
  return (last_.mean_theta - previous_.mean_theta) / period_;
}

}  // namespace sleigh::control
