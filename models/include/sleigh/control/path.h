// Path geometry for vector pursuit (4.1.1): arc-length parametrised lines, circles and
// polylines, closest points, the look-ahead point, tangents and signed cross-track distances.
//
// Arc length s grows in the direction of travel. Lines and circles are unbounded in s (a circle
// is unwrapped: s and s + 2 pi R are the same point, and the closest-point search stays near a
// hint so progress is continuous). Polylines run from s = 0 to length(); beyond the ends they
// are continued along the first and last segments' tangents (what the look-ahead sees when the
// sleigh holds the last heading).
#pragma once

#include <vector>

#include "sleigh/control/goal.h"

namespace sleigh::control {

struct PathPoint {
  double s = 0.0;  // [m] arc length
  double x = 0.0, y = 0.0;
  double heading = 0.0;  // [rad] tangent direction at s
};

class PathGeometry {
 public:
  explicit PathGeometry(const Path& path);  // the path must pass control::Validate

  PathPoint At(double s) const;
  // The closest point to (px, py). For circles and polylines the search stays within
  // [hint - window, hint + window] of arc length (window >= one look-ahead), so a sleigh never
  // jumps to another lap or another branch of a self-crossing polyline.
  PathPoint Closest(double px, double py, double hint, double window) const;
  // The first point beyond `from` (larger s) at distance L from (px, py). When (px, py) is
  // farther than L from the path there is none and `from` is returned: the sleigh then heads
  // straight for the path.
  PathPoint Lookahead(double px, double py, const PathPoint& from, double L) const;
  // Signed distance of (px, py) from the tangent line at `p`: positive to the left of travel.
  static double CrossTrack(const PathPoint& p, double px, double py);

  bool bounded() const { return kind_ == Kind::kPolyline; }
  double length() const { return length_; }  // polylines only
  // Signed curvature [1/m] at s (circles: +-1/R, lines and polyline segments: 0).
  double Curvature(double s) const;
  // Circles only.
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  double radius() const { return radius_; }
  // A copy of this circle with another radius (same centre and direction).
  PathGeometry WithRadius(double radius) const;

 private:
  enum class Kind { kLine, kCircle, kPolyline };
  PathPoint PolylineAt(double s) const;
  PathPoint CircleAt(double s) const;

  Kind kind_;
  // line
  double x0_ = 0.0, y0_ = 0.0, direction_ = 0.0;
  // circle: s = radius * (phi - phi0) * sense
  double cx_ = 0.0, cy_ = 0.0, radius_ = 1.0, sense_ = 1.0;
  // polyline
  std::vector<double> xs_, ys_, s_;  // vertices and their arc length
  double length_ = 0.0;
};

}  // namespace sleigh::control
