// Goals: what a user asks of one sleigh. Plain data, validated by MakeController (controller.h).
// The same structs back `sleigh-analyze track`, `sleighctl goal` and the DDS Goal union.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "sleigh/control/periodic.h"

namespace sleigh::control {

inline constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
inline bool IsSet(double v) { return !std::isnan(v); }

// tau = tau0 + A sin/cos(Omega t + phi): open loop.
struct PeriodicGoal {
  PeriodicTorque torque;
};

enum class HeadingLaw {
  kProportional,  // (4.4): tau = tau0 + A cos(Omega t) + K sin(theta - theta_r)
  kIntegral,      // (3.11)-(3.12): tau = A sin(Omega t) - K_I int_{t-T}^{t} (theta - theta_r) dt
};

// Average planar speed v_bar [m/s] along a mean heading [rad]. heading unset = speed only
// (the only form for models without a heading law).
struct SpeedHeadingGoal {
  double speed = 0.2;
  double heading = kUnset;
  double Omega = 1.0;  // [rad/s] forcing frequency
  HeadingLaw law = HeadingLaw::kProportional;
  double gain = kUnset;  // K of (4.4) (default -1) or K_I of (3.11) (default m b u_c / 2T^2)
};

// Paths in the world frame.
struct LinePath {  // the line through (x0, y0) with direction angle `direction`
  double x0 = 0.0, y0 = 0.0, direction = 0.0;
};
struct CirclePath {  // centre, radius > 0, travelled counter-clockwise unless clockwise
  double cx = 0.0, cy = 0.0, radius = 1.0;
  bool clockwise = false;
};
struct WaypointPath {  // polyline through >= 2 distinct points, arc-length parametrised
  std::vector<std::array<double, 2>> points;
};
using Path = std::variant<LinePath, CirclePath, WaypointPath>;

// What happens at the end of a waypoint path (lines and circles have no end).
enum class PathEnd {
  kStop,         // propulsion off: the periodic amplitude and offset go to zero, the sleigh coasts
  kHoldHeading,  // keep the speed and the last segment's heading
};

// Vector pursuit along a path (4.1.1) at an average speed.
struct PathGoal {
  Path path;
  double speed = 0.2;      // [m/s]
  double lookahead = 2.0;  // [m] L
  double Omega = 1.0;      // [rad/s]
  double gain = -1.0;      // K of (4.4)
  PathEnd end = PathEnd::kStop;
};

// Switch potential wells of a bistable model (8.2.4): PD on the shape angle until it is within
// `tolerance` of the target well, then resume the periodic input `resume`.
struct WellGoal {
  int well = 1;  // 0: the well at the smaller shape angle, 1: the larger
  // Unset gains take the model's default, ModelInfo::control.well_gains: K_p = K_d = 400 on the
  // Kresling sleigh (Fig. 8.12); K_p = 2, K_d = 0.5 on the compliant sleigh, whose torque
  // reaches phi only through the coupling (400 there peaks at thousands of N m and rings; these
  // settle in ~20 s).
  double Kp = kUnset;       // [N m/rad]
  double Kd = kUnset;       // [N m s/rad]
  double tolerance = 0.01;  // [rad] e
  // [rad/s] also wait until |shape rate| is below this (the text checks the angle only, but a
  // shape that arrives fast overshoots out of a shallow well once the periodic input resumes).
  // Unset: tolerance per second.
  double rate_tolerance = kUnset;
  PeriodicTorque resume;  // input after the switch (A = 0: none)
};

struct NoGoal {};

using Goal = std::variant<NoGoal, PeriodicGoal, SpeedHeadingGoal, PathGoal, WellGoal>;

// The goal kinds in the order of the Goal variant: the one table that the kind names, the control
// modes of the wire (sleigh/protocol/codes.h: none, external, then these) and the goal grammar's
// keywords (goal_grammar.h) derive from. A new kind is a new alternative of Goal and a row here.
struct GoalKindInfo {
  const char* name;     // GoalKind(), the control mode's name, ControllerStatus.kind
  const char* keyword;  // the goal grammar's prefix, "speed:v=0.2"
};
inline constexpr GoalKindInfo kGoalKinds[] = {{"none", "none"},
                                              {"periodic", "periodic"},
                                              {"speed_heading", "speed"},
                                              {"path", "path"},
                                              {"well", "well"}};
static_assert(sizeof(kGoalKinds) / sizeof(kGoalKinds[0]) == std::variant_size_v<Goal>,
              "one row of kGoalKinds per alternative of Goal");

// The index of alternative T in Goal (a compile error for a type that is not one).
template <class T, size_t I = 0>
constexpr size_t GoalIndex() {
  static_assert(I < std::variant_size_v<Goal>, "not a goal type");
  if constexpr (std::is_same_v<std::variant_alternative_t<I, Goal>, T>)
    return I;
  else
    return GoalIndex<T, I + 1>();
}

// "none", "periodic", "speed_heading", "path", "well".
inline std::string GoalKind(const Goal& goal) { return kGoalKinds[goal.index()].name; }

}  // namespace sleigh::control
