#include "goal_grammar.h"

#include "sleigh/control/controller.h"

namespace sleigh::cli {
namespace {

struct Tokens {
  std::vector<double> numbers;                            // positional, in order
  std::vector<std::pair<std::string, std::string>> named; // name=value
};

// Splits "a,b;c,d,k=v" into positional numbers and named options.
Tokens Tokenize(const std::string& what, const std::string& text, char point_separator) {
  Tokens t;
  for (const std::string& chunk : Split(text, point_separator)) {
    for (const std::string& item : Split(chunk, ',')) {
      if (item.empty()) continue;
      const size_t eq = item.find('=');
      if (eq == std::string::npos) t.numbers.push_back(ParseNumber(what, item));
      else t.named.emplace_back(item.substr(0, eq), item.substr(eq + 1));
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


control::Goal ParsePath(const std::string& option, const std::string& rest) {
  const std::string what = option + " path";
  const size_t colon = rest.find(':');
  const std::string shape = rest.substr(0, colon);
  const std::string args = colon == std::string::npos ? "" : rest.substr(colon + 1);
  control::PathGoal goal;
  Tokens t = Tokenize(what + ":" + shape, args, shape == "waypoints" ? ';' : '\0');
  if (shape == "line") {
    if (t.numbers.size() != 3) throw UsageError(what + ":line needs X0,Y0,DIR");
    goal.path = control::LinePath{t.numbers[0], t.numbers[1], t.numbers[2]};
  } else if (shape == "circle") {
    if (t.numbers.size() != 3) throw UsageError(what + ":circle needs CX,CY,R");
    goal.path = control::CirclePath{t.numbers[0], t.numbers[1], t.numbers[2], false};
    goal.lookahead = 1.5;
  } else if (shape == "waypoints") {
    if (t.numbers.size() % 2 != 0) throw UsageError(what + ":waypoints needs X,Y pairs separated by ';'");
    control::WaypointPath w;
    for (size_t i = 0; i + 1 < t.numbers.size(); i += 2) w.points.push_back({t.numbers[i], t.numbers[i + 1]});
    goal.path = w;
  } else {
    throw UsageError(what + ": unknown shape '" + shape + "', expected line, circle or waypoints");
  }
  for (const auto& [key, value] : t.named) {
    if (key == "v") goal.speed = Number(what, key, value);
    else if (key == "L") goal.lookahead = Number(what, key, value);
    else if (key == "Omega") goal.Omega = Number(what, key, value);
    else if (key == "K") goal.gain = Number(what, key, value);
    else if (key == "cw" && shape == "circle")
      std::get<control::CirclePath>(goal.path).clockwise = Number(what, key, value) != 0.0;
    else if (key == "end" && shape == "waypoints") {
      if (value == "stop") goal.end = control::PathEnd::kStop;
      else if (value == "hold") goal.end = control::PathEnd::kHoldHeading;
      else throw UsageError(what + " end: '" + value + "', expected stop or hold");
    } else {
      Unknown(what, key, "v, L, Omega, K (cw for circles, end for waypoints)");
    }
  }
  return goal;
}

control::Goal ParseSpeed(const std::string& option, const std::string& rest) {
  const std::string what = option + " speed";
  Tokens t = Tokenize(what, rest, '\0');
  if (!t.numbers.empty()) throw UsageError(what + ": expected name=value options, e.g. v=0.2,heading=1.57");
  control::SpeedHeadingGoal goal;
  bool has_speed = false;
  for (const auto& [key, value] : t.named) {
    if (key == "v") { goal.speed = Number(what, key, value); has_speed = true; }
    else if (key == "heading") goal.heading = Number(what, key, value);
    else if (key == "Omega") goal.Omega = Number(what, key, value);
    else if (key == "K") goal.gain = Number(what, key, value);
    else if (key == "law") {
      if (value == "proportional" || value == "p") goal.law = control::HeadingLaw::kProportional;
      else if (value == "integral" || value == "i") goal.law = control::HeadingLaw::kIntegral;
      else throw UsageError(what + " law: '" + value + "', expected proportional or integral");
    } else {
      Unknown(what, key, "v, heading, Omega, K, law");
    }
  }
  if (!has_speed) throw UsageError(what + ": needs v=SPEED");
  return goal;
}

control::Goal ParseWell(const std::string& option, const std::string& rest) {
  const std::string what = option + " well";
  Tokens t = Tokenize(what, rest, '\0');
  control::WellGoal goal;
  bool has_target = false;
  for (const auto& [key, value] : t.named) {
    if (key == "to") {
      const double v = Number(what, key, value);
      if (v != 0.0 && v != 1.0) throw UsageError(what + " to: '" + value + "', expected 0 or 1");
      goal.well = static_cast<int>(v);
      has_target = true;
    } else if (key == "Kp") goal.Kp = Number(what, key, value);
    else if (key == "Kd") goal.Kd = Number(what, key, value);
    else if (key == "e") goal.tolerance = Number(what, key, value);
    else if (key == "e_rate") goal.rate_tolerance = Number(what, key, value);
    else if (key == "A") goal.resume.A = Number(what, key, value);
    else if (key == "Omega") goal.resume.Omega = Number(what, key, value);
    else if (key == "tau0") goal.resume.tau0 = Number(what, key, value);
    else if (key == "phase") {
      if (value == "sin") goal.resume.wave = control::Wave::kSin;
      else if (value == "cos") goal.resume.wave = control::Wave::kCos;
      else throw UsageError(what + " phase: '" + value + "', expected sin or cos");
    } else {
      Unknown(what, key, "to, Kp, Kd, e, e_rate, A, Omega, tau0, phase");
    }
  }
  if (!has_target) throw UsageError(what + ": needs to=0|1 (the target well)");
  return goal;
}

}  // namespace

control::Goal ParseGoal(const std::string& text, const std::string& option) {
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : text.substr(colon + 1);
  control::Goal goal;
  if (kind == "none") goal = control::NoGoal{};
  else if (kind == "periodic") goal = control::PeriodicGoal{ParseTorque(text, option)};
  else if (kind == "speed") goal = ParseSpeed(option, rest);
  else if (kind == "path") goal = ParsePath(option, rest);
  else if (kind == "well") goal = ParseWell(option, rest);
  else throw UsageError(option + ": unknown kind '" + kind + "', expected none, periodic, speed, path or well");
  try {
    control::Validate(goal);
  } catch (const models::ParameterError& e) {
    throw UsageError(option + ": " + e.what());
  }
  return goal;
}

}  // namespace sleigh::cli
