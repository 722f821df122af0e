#include "sleigh/control/path.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sleigh::control {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Smallest t >= t_min with |a + t d - p| = L, or NaN. a, d, p as (x, y).
double FirstCrossing(double ax, double ay, double dx, double dy, double px, double py, double L,
                     double t_min, double t_max) {
  const double rx = ax - px, ry = ay - py;
  const double qa = dx * dx + dy * dy, qb = 2.0 * (rx * dx + ry * dy),
               qc = rx * rx + ry * ry - L * L;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (qa <= 0.0 || disc < 0.0) return std::numeric_limits<double>::quiet_NaN();
  const double root = std::sqrt(disc);
  for (double t : {(-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)})
    if (t >= t_min && t <= t_max) return t;
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

PathGeometry::PathGeometry(const Path& path) {
  if (const auto* line = std::get_if<LinePath>(&path)) {
    kind_ = Kind::kLine;
    x0_ = line->x0;
    y0_ = line->y0;
    direction_ = line->direction;
  } else if (const auto* circle = std::get_if<CirclePath>(&path)) {
    kind_ = Kind::kCircle;
    cx_ = circle->cx;
    cy_ = circle->cy;
    radius_ = circle->radius;
    sense_ = circle->clockwise ? -1.0 : 1.0;
  } else {
    kind_ = Kind::kPolyline;
    double s = 0.0;
    const auto& points = std::get<WaypointPath>(path).points;
    for (size_t i = 0; i < points.size(); ++i) {
      if (i > 0) s += std::hypot(points[i][0] - points[i - 1][0], points[i][1] - points[i - 1][1]);
      xs_.push_back(points[i][0]);
      ys_.push_back(points[i][1]);
      s_.push_back(s);
    }
    length_ = s;
  }
}

PathGeometry PathGeometry::WithRadius(double radius) const {
  PathGeometry copy = *this;
  copy.radius_ = radius;
  return copy;
}

PathPoint PathGeometry::CircleAt(double s) const {
  const double phi = sense_ * s / radius_;
  return {s, cx_ + radius_ * std::cos(phi), cy_ + radius_ * std::sin(phi),
          phi + sense_ * kPi / 2.0};
}

PathPoint PathGeometry::PolylineAt(double s) const {
  // Segment i runs from vertex i to i + 1; the first and last extend beyond the ends.
  const size_t last = xs_.size() - 2;
  size_t i = 0;
  if (s >= s_.back()) {
    i = last;
  } else if (s > 0.0) {
    i = static_cast<size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin()) - 1;
    i = std::min(i, last);
  }
  const double dx = xs_[i + 1] - xs_[i], dy = ys_[i + 1] - ys_[i];
  const double len = s_[i + 1] - s_[i];
  const double t = (s - s_[i]) / len;
  return {s, xs_[i] + t * dx, ys_[i] + t * dy, std::atan2(dy, dx)};
}

PathPoint PathGeometry::At(double s) const {
  switch (kind_) {
    case Kind::kLine:
      return {s, x0_ + s * std::cos(direction_), y0_ + s * std::sin(direction_), direction_};
    case Kind::kCircle:
      return CircleAt(s);
    case Kind::kPolyline:
      break;
  }
  return PolylineAt(s);
}

PathPoint PathGeometry::Closest(double px, double py, double hint, double window) const {
  switch (kind_) {
    case Kind::kLine:
      return At((px - x0_) * std::cos(direction_) + (py - y0_) * std::sin(direction_));
    case Kind::kCircle: {
      const double phi = std::atan2(py - cy_, px - cx_);
      const double lap = 2.0 * kPi * radius_;
      double s = sense_ * radius_ * phi;
      s += lap * std::round((hint - s) / lap);  // the lap nearest the hint
      return CircleAt(s);
    }
    case Kind::kPolyline:
      break;
  }
  PathPoint best;
  double best_d2 = std::numeric_limits<double>::infinity();
  const size_t segments = xs_.size() - 1;
  for (size_t i = 0; i < segments; ++i) {
    if (s_[i + 1] < hint - window && i + 1 < segments) continue;
    if (s_[i] > hint + window && i > 0) break;
    const double dx = xs_[i + 1] - xs_[i], dy = ys_[i + 1] - ys_[i];
    const double len = s_[i + 1] - s_[i];
    double t = ((px - xs_[i]) * dx + (py - ys_[i]) * dy) / (len * len);
    const double lo = i == 0 ? -std::numeric_limits<double>::infinity() : 0.0;
    const double hi = i + 1 == segments ? std::numeric_limits<double>::infinity() : 1.0;
    t = std::clamp(t, lo, hi);
    const double x = xs_[i] + t * dx, y = ys_[i] + t * dy;
    const double d2 = (x - px) * (x - px) + (y - py) * (y - py);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = {s_[i] + t * len, x, y, std::atan2(dy, dx)};
    }
  }
  return best;
}

PathPoint PathGeometry::Lookahead(double px, double py, const PathPoint& from, double L) const {
  if (std::hypot(from.x - px, from.y - py) >= L) return from;
  switch (kind_) {
    case Kind::kLine: {
      const double d = CrossTrack(from, px, py);
      return At(from.s + std::sqrt(L * L - d * d));
    }
    case Kind::kCircle: {
      const double r = std::hypot(px - cx_, py - cy_);
      if (r <= 0.0) return from;
      const double cos_delta = (r * r + radius_ * radius_ - L * L) / (2.0 * r * radius_);
      if (cos_delta > 1.0 || cos_delta < -1.0) return from;
      // The closest point is radially aligned with (px, py); the look-ahead is delta further on.
      return CircleAt(from.s + radius_ * std::acos(cos_delta));
    }
    case Kind::kPolyline:
      break;
  }
  const size_t segments = xs_.size() - 1;
  for (size_t i = 0; i < segments; ++i) {
    const double len = s_[i + 1] - s_[i];
    const bool last = i + 1 == segments;
    if (!last && s_[i + 1] <= from.s) continue;
    const double dx = xs_[i + 1] - xs_[i], dy = ys_[i + 1] - ys_[i];
    const double t_min = std::max(0.0, (from.s - s_[i]) / len);
    const double t_max = last ? std::numeric_limits<double>::infinity() : 1.0;
    const double t = FirstCrossing(xs_[i], ys_[i], dx, dy, px, py, L, t_min, t_max);
    if (!std::isnan(t))
      return {s_[i] + t * len, xs_[i] + t * dx, ys_[i] + t * dy, std::atan2(dy, dx)};
  }
  return from;
}

double PathGeometry::CrossTrack(const PathPoint& p, double px, double py) {
  return -std::sin(p.heading) * (px - p.x) + std::cos(p.heading) * (py - p.y);
}

double PathGeometry::Curvature(double) const {
  return kind_ == Kind::kCircle ? sense_ / radius_ : 0.0;
}

}  // namespace sleigh::control
