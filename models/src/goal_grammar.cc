#include "sleigh/control/goal_grammar.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "sleigh/control/controller.h"

namespace sleigh::control {
namespace {

using UsageError = GoalSyntaxError;

struct Tokens {
  std::vector<double> numbers;                             // positional, in order
  std::vector<std::pair<std::string, std::string>> named;  // name=value
};

// Splits "a,b;c,d,k=v" into positional numbers and named options.
Tokens Tokenize(const std::string& what, const std::string& text, char point_separator) {
  Tokens t;
  for (const std::string& chunk : Split(text, point_separator)) {
    for (const std::string& item : Split(chunk, ',')) {
      if (item.empty()) continue;
      const size_t eq = item.find('=');
      if (eq == std::string::npos)
        t.numbers.push_back(ParseNumber(what, item));
      else
        t.named.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    }
  }
  return t;
}

double Number(const std::string& what, const std::string& key, const std::string& value) {
  return ParseNumber(what + " " + key, value);
}

[[noreturn]] void Unknown(const std::string& what, const std::string& key, const char* known) {
  throw UsageError(what + ": unknown option '" + key + "', expected " + known);
}

Goal ParsePath(const std::string& option, const std::string& rest) {
  const std::string what = option + " path";
  const size_t colon = rest.find(':');
  const std::string shape = rest.substr(0, colon);
  const std::string args = colon == std::string::npos ? "" : rest.substr(colon + 1);
  PathGoal goal;
  Tokens t = Tokenize(what + ":" + shape, args, shape == "waypoints" ? ';' : '\0');
  if (shape == "line") {
    if (t.numbers.size() != 3) throw UsageError(what + ":line needs X0,Y0,DIR");
    goal.path = LinePath{t.numbers[0], t.numbers[1], t.numbers[2]};
  } else if (shape == "circle") {
    if (t.numbers.size() != 3) throw UsageError(what + ":circle needs CX,CY,R");
    goal.path = CirclePath{t.numbers[0], t.numbers[1], t.numbers[2], false};
    goal.lookahead = 1.5;
  } else if (shape == "waypoints") {
    if (t.numbers.size() % 2 != 0)
      throw UsageError(what + ":waypoints needs X,Y pairs separated by ';'");
    WaypointPath w;
    for (size_t i = 0; i + 1 < t.numbers.size(); i += 2)
      w.points.push_back({t.numbers[i], t.numbers[i + 1]});
    goal.path = w;
  } else {
    throw UsageError(what + ": unknown shape '" + shape + "', expected line, circle or waypoints");
  }
  for (const auto& [key, value] : t.named) {
    if (key == "v")
      goal.speed = Number(what, key, value);
    else if (key == "L")
      goal.lookahead = Number(what, key, value);
    else if (key == "Omega")
      goal.Omega = Number(what, key, value);
    else if (key == "K")
      goal.gain = Number(what, key, value);
    else if (key == "cw" && shape == "circle")
      std::get<CirclePath>(goal.path).clockwise = Number(what, key, value) != 0.0;
    else if (key == "end" && shape == "waypoints") {
      if (value == "stop")
        goal.end = PathEnd::kStop;
      else if (value == "hold")
        goal.end = PathEnd::kHoldHeading;
      else
        throw UsageError(what + " end: '" + value + "', expected stop or hold");
    } else {
      Unknown(what, key, "v, L, Omega, K (cw for circles, end for waypoints)");
    }
  }
  return goal;
}

Goal ParseSpeed(const std::string& option, const std::string& rest) {
  const std::string what = option + " speed";
  Tokens t = Tokenize(what, rest, '\0');
  if (!t.numbers.empty())
    throw UsageError(what + ": expected name=value options, e.g. v=0.2,heading=1.57");
  SpeedHeadingGoal goal;
  bool has_speed = false;
  for (const auto& [key, value] : t.named) {
    if (key == "v") {
      goal.speed = Number(what, key, value);
      has_speed = true;
    } else if (key == "heading")
      goal.heading = Number(what, key, value);
    else if (key == "Omega")
      goal.Omega = Number(what, key, value);
    else if (key == "K")
      goal.gain = Number(what, key, value);
    else if (key == "law") {
      if (value == "proportional" || value == "p")
        goal.law = HeadingLaw::kProportional;
      else if (value == "integral" || value == "i")
        goal.law = HeadingLaw::kIntegral;
      else
        throw UsageError(what + " law: '" + value + "', expected proportional or integral");
    } else {
      Unknown(what, key, "v, heading, Omega, K, law");
    }
  }
  if (!has_speed) throw UsageError(what + ": needs v=SPEED");
  return goal;
}

Goal ParseWell(const std::string& option, const std::string& rest) {
  const std::string what = option + " well";
  Tokens t = Tokenize(what, rest, '\0');
  WellGoal goal;
  bool has_target = false;
  for (const auto& [key, value] : t.named) {
    if (key == "to") {
      const double v = Number(what, key, value);
      if (v != 0.0 && v != 1.0) throw UsageError(what + " to: '" + value + "', expected 0 or 1");
      goal.well = static_cast<int>(v);
      has_target = true;
    } else if (key == "Kp")
      goal.Kp = Number(what, key, value);
    else if (key == "Kd")
      goal.Kd = Number(what, key, value);
    else if (key == "e")
      goal.tolerance = Number(what, key, value);
    else if (key == "e_rate")
      goal.rate_tolerance = Number(what, key, value);
    else if (key == "A")
      goal.resume.A = Number(what, key, value);
    else if (key == "Omega")
      goal.resume.Omega = Number(what, key, value);
    else if (key == "tau0")
      goal.resume.tau0 = Number(what, key, value);
    else if (key == "phase") {
      if (value == "sin")
        goal.resume.wave = Wave::kSin;
      else if (value == "cos")
        goal.resume.wave = Wave::kCos;
      else
        throw UsageError(what + " phase: '" + value + "', expected sin or cos");
    } else {
      Unknown(what, key, "to, Kp, Kd, e, e_rate, A, Omega, tau0, phase");
    }
  }
  if (!has_target) throw UsageError(what + ": needs to=0|1 (the target well)");
  return goal;
}

std::string KnownKinds() {
  std::string list;
  constexpr size_t n = sizeof(kGoalKinds) / sizeof(kGoalKinds[0]);
  for (size_t i = 0; i < n; ++i)
    list += std::string(i == 0 ? "" : i + 1 == n ? " or " : ", ") + kGoalKinds[i].keyword;
  return list;
}

}  // namespace

double ParseNumber(const std::string& what, const std::string& text) {
  if (text.empty()) throw UsageError(what + ": empty value, expected a number");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0')
    throw UsageError(what + ": '" + text + "' is not a number");
  // ERANGE: an overflow is out of range; an underflow (4.9e-324, a denormal) is a number.
  if (errno == ERANGE && std::abs(v) > 1.0)
    throw UsageError(what + ": '" + text + "' is out of range");
  if (!std::isfinite(v)) throw UsageError(what + ": '" + text + "' is not finite");
  return v;
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string current;
  for (char ch : text) {
    if (ch == separator) {
      parts.push_back(current);
      current.clear();
    } else {
      current += ch;
    }
  }
  parts.push_back(current);
  return parts;
}

PeriodicTorque ParseTorque(const std::string& text, const std::string& option) {
  PeriodicTorque torque;
  if (text == "none") return torque;
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (kind != "periodic" && kind != "constant")
    throw UsageError(option + ": unknown kind '" + kind +
                     "', expected periodic:..., constant:tau=V or none");
  for (const std::string& item : Split(rest, ',')) {
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw UsageError(option + ": '" + item + "' is not name=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (kind == "constant") {
      if (key != "tau")
        throw UsageError(option + " constant: unknown field '" + key + "', expected tau");
      torque.tau0 = ParseNumber(option + " tau", value);
    } else if (key == "A") {
      torque.A = ParseNumber(option + " A", value);
    } else if (key == "Omega") {
      torque.Omega = ParseNumber(option + " Omega", value);
    } else if (key == "tau0") {
      torque.tau0 = ParseNumber(option + " tau0", value);
    } else if (key == "phi") {
      torque.phi = ParseNumber(option + " phi", value);
    } else if (key == "phase") {
      if (value == "sin")
        torque.wave = Wave::kSin;
      else if (value == "cos")
        torque.wave = Wave::kCos;
      else
        throw UsageError(option + " phase: '" + value + "', expected sin or cos");
    } else {
      throw UsageError(option + ": unknown field '" + key +
                       "', expected A, Omega, tau0, phi, phase");
    }
  }
  try {
    Validate(torque);
  } catch (const models::ParameterError& e) {
    throw UsageError(std::string(option + ": ") + e.what());
  }
  return torque;
}

Goal ParseGoal(const std::string& text, const std::string& option) {
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : text.substr(colon + 1);
  // One parser per row of kGoalKinds, in its order.
  using Parser =
      Goal (*)(const std::string& text, const std::string& option, const std::string& rest);
  static constexpr Parser kParsers[] = {
      [](const std::string&, const std::string&, const std::string&) -> Goal { return NoGoal{}; },
      [](const std::string& text, const std::string& option, const std::string&) -> Goal {
        return PeriodicGoal{ParseTorque(text, option)};
      },
      [](const std::string&, const std::string& option, const std::string& rest) {
        return ParseSpeed(option, rest);
      },
      [](const std::string&, const std::string& option, const std::string& rest) {
        return ParsePath(option, rest);
      },
      [](const std::string&, const std::string& option, const std::string& rest) {
        return ParseWell(option, rest);
      },
  };
  static_assert(sizeof(kParsers) / sizeof(kParsers[0]) ==
                sizeof(kGoalKinds) / sizeof(kGoalKinds[0]));
  static_assert(GoalIndex<SpeedHeadingGoal>() == 2 && GoalIndex<PathGoal>() == 3 &&
                GoalIndex<WellGoal>() == 4);
  for (size_t i = 0; i < sizeof(kGoalKinds) / sizeof(kGoalKinds[0]); ++i) {
    if (kind != kGoalKinds[i].keyword) continue;
    Goal goal = kParsers[i](text, option, rest);
    try {
      Validate(goal);
    } catch (const models::ParameterError& e) {
      throw UsageError(option + ": " + e.what());
    }
    return goal;
  }
  throw UsageError(option + ": unknown kind '" + kind + "', expected " + KnownKinds());
}

}  // namespace sleigh::control
