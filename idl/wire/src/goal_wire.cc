#include "sleigh/wire/goal_wire.h"
#include "sequences.h"

#include <stdexcept>

namespace sleigh::wire {
namespace {

constexpr size_t kMaxPoints = 1000;  // sequence<Point2, 1000>

sleigh_PeriodicInput ToWire(const control::PeriodicTorque& p) {
  sleigh_PeriodicInput out{};
  out.A = p.A;
  out.Omega = p.Omega;
  out.tau0 = p.tau0;
  out.phi = p.phi;
  out.wave = p.wave == control::Wave::kSin ? sleigh_WAVE_SIN : sleigh_WAVE_COS;
  return out;
}

control::PeriodicTorque FromWire(const sleigh_PeriodicInput& p) {
  control::PeriodicTorque out;
  out.A = p.A;
  out.Omega = p.Omega;
  out.tau0 = p.tau0;
  out.phi = p.phi;
  out.wave = RawEnum(p.wave) == sleigh_WAVE_COS ? control::Wave::kCos : control::Wave::kSin;
  return out;
}

}  // namespace

void ToWire(const control::Goal& goal, WireGoal* out) {
  out->spec = sleigh_GoalSpec{};
  out->points.clear();
  sleigh_GoalSpec& s = out->spec;
  if (std::holds_alternative<control::NoGoal>(goal)) {
    s._d = sleigh_GOAL_NONE;
  } else if (const auto* g = std::get_if<control::PeriodicGoal>(&goal)) {
    s._d = sleigh_GOAL_PERIODIC;
    s._u.periodic = ToWire(g->torque);
  } else if (const auto* g = std::get_if<control::SpeedHeadingGoal>(&goal)) {
    s._d = sleigh_GOAL_SPEED_HEADING;
    auto& w = s._u.speed_heading;
    w.speed = g->speed;
    w.has_heading = control::IsSet(g->heading);
    w.heading = w.has_heading ? g->heading : 0.0;
    w.Omega = g->Omega;
    w.law =
        g->law == control::HeadingLaw::kIntegral ? sleigh_LAW_INTEGRAL : sleigh_LAW_PROPORTIONAL;
    w.has_gain = control::IsSet(g->gain);
    w.gain = w.has_gain ? g->gain : 0.0;
  } else if (const auto* g = std::get_if<control::PathGoal>(&goal)) {
    s._d = sleigh_GOAL_PATH;
    auto& w = s._u.path;
    if (const auto* line = std::get_if<control::LinePath>(&g->path)) {
      w.shape._d = sleigh_PATH_LINE;
      w.shape._u.line = {line->x0, line->y0, line->direction};
    } else if (const auto* circle = std::get_if<control::CirclePath>(&g->path)) {
      w.shape._d = sleigh_PATH_CIRCLE;
      w.shape._u.circle = {circle->cx, circle->cy, circle->radius, circle->clockwise};
    } else {
      const auto& points = std::get<control::WaypointPath>(g->path).points;
      if (points.size() > kMaxPoints)
        throw std::invalid_argument("path: at most " + std::to_string(kMaxPoints) + " waypoints");
      for (const auto& p : points) out->points.push_back({p[0], p[1]});
      w.shape._d = sleigh_PATH_WAYPOINTS;
      const auto n = static_cast<uint32_t>(out->points.size());
      w.shape._u.points = {n, n, out->points.data(), false};
    }
    w.speed = g->speed;
    w.lookahead = g->lookahead;
    w.Omega = g->Omega;
    w.gain = g->gain;
    w.at_end = g->end == control::PathEnd::kHoldHeading ? sleigh_END_HOLD_HEADING : sleigh_END_STOP;
  } else if (const auto* g = std::get_if<control::WellGoal>(&goal)) {
    s._d = sleigh_GOAL_WELL;
    auto& w = s._u.well;
    w.target = g->well;
    w.Kp = g->Kp;
    w.Kd = g->Kd;
    w.tolerance = g->tolerance;
    w.resume = ToWire(g->resume);
    w.rate_tolerance = g->rate_tolerance;
  }
}

control::Goal FromWire(const sleigh_GoalSpec& s) {
  switch (RawEnum(s._d)) {
    case sleigh_GOAL_NONE:
      return control::NoGoal{};
    case sleigh_GOAL_PERIODIC:
      return control::PeriodicGoal{FromWire(s._u.periodic)};
    case sleigh_GOAL_SPEED_HEADING: {
      const auto& w = s._u.speed_heading;
      control::SpeedHeadingGoal g;
      g.speed = w.speed;
      g.heading = w.has_heading ? w.heading : control::kUnset;
      g.Omega = w.Omega;
      g.law = RawEnum(w.law) == sleigh_LAW_INTEGRAL ? control::HeadingLaw::kIntegral
                                                    : control::HeadingLaw::kProportional;
      g.gain = w.has_gain ? w.gain : control::kUnset;
      return g;
    }
    case sleigh_GOAL_PATH: {
      const auto& w = s._u.path;
      control::PathGoal g;
      switch (RawEnum(w.shape._d)) {
        case sleigh_PATH_LINE:
          g.path =
              control::LinePath{w.shape._u.line.x0, w.shape._u.line.y0, w.shape._u.line.direction};
          break;
        case sleigh_PATH_CIRCLE:
          g.path = control::CirclePath{w.shape._u.circle.cx, w.shape._u.circle.cy,
                                       w.shape._u.circle.radius, w.shape._u.circle.clockwise};
          break;
        case sleigh_PATH_WAYPOINTS: {
          control::WaypointPath path;
          for (uint32_t i = 0; i < w.shape._u.points._length; ++i)
            path.points.push_back(
                {w.shape._u.points._buffer[i].px, w.shape._u.points._buffer[i].py});
          g.path = path;
          break;
        }
        case sleigh_PATH_NONE:
          throw std::invalid_argument(
              "goal.path: no shape (path kind none): the sample ends "
              "before it, as a client built from an older IDL sends it");
        default:
          throw std::invalid_argument("goal.path: unknown path kind " +
                                      std::to_string(RawEnum(w.shape._d)));
      }
      g.speed = w.speed;
      g.lookahead = w.lookahead;
      g.Omega = w.Omega;
      g.gain = w.gain;
      g.end = RawEnum(w.at_end) == sleigh_END_HOLD_HEADING ? control::PathEnd::kHoldHeading
                                                           : control::PathEnd::kStop;
      return g;
    }
    case sleigh_GOAL_WELL: {
      const auto& w = s._u.well;
      control::WellGoal g;
      g.well = w.target;
      g.Kp = w.Kp;
      g.Kd = w.Kd;
      g.tolerance = w.tolerance;
      g.resume = FromWire(w.resume);
      g.rate_tolerance = w.rate_tolerance;
      return g;
    }
  }
  throw std::invalid_argument("goal: unknown goal kind " + std::to_string(RawEnum(s._d)));
}

std::vector<sleigh_NamedValue> ToWire(const models::ParamMap& values) {
  std::vector<sleigh_NamedValue> out;
  out.reserve(values.size());
  for (const auto& [name, value] : values) {
    sleigh_NamedValue v{};
    CopyBounded(v.name, name);
    v.value = value;
    out.push_back(v);
  }
  return out;
}

models::ParamMap FromWire(const sleigh_NamedValues& values, const std::string& list) {
  models::ParamMap out;
  for (uint32_t i = 0; i < values._length; ++i) {
    if (!out.emplace(values._buffer[i].name, values._buffer[i].value).second)
      throw std::invalid_argument(list + "." + values._buffer[i].name + ": given twice");
  }
  return out;
}

}  // namespace sleigh::wire
