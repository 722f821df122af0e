#include "sleigh/json/fields_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <variant>

#include "sleigh/protocol/overloaded.h"

namespace sleigh::json {
namespace {

ordered_json TorqueJson(const control::PeriodicTorque& p) {
  return {{"A", JsonNum(p.A)},
          {"Omega", JsonNum(p.Omega)},
          {"tau0", JsonNum(p.tau0)},
          {"phi", JsonNum(p.phi)},
          {"wave", p.wave == control::Wave::kSin ? "sin" : "cos"}};
}

ordered_json PathJson(const control::Path& path) {
  return std::visit(protocol::Overloaded{
                        [](const control::LinePath& l) -> ordered_json {
                          return {{"kind", "line"},
                                  {"x0", JsonNum(l.x0)},
                                  {"y0", JsonNum(l.y0)},
                                  {"direction", JsonNum(l.direction)}};
                        },
                        [](const control::CirclePath& c) -> ordered_json {
                          return {{"kind", "circle"},
                                  {"cx", JsonNum(c.cx)},
                                  {"cy", JsonNum(c.cy)},
                                  {"radius", JsonNum(c.radius)},
                                  {"clockwise", c.clockwise}};
                        },
                        [](const control::WaypointPath& w) -> ordered_json {
                          ordered_json points = ordered_json::array();
                          for (const auto& p : w.points)
                            points.push_back({JsonNum(p[0]), JsonNum(p[1])});
                          return {{"kind", "waypoints"}, {"points", points}};
                        },
                    },
                    path);
}

}  // namespace

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

ordered_json JsonNum(double v) {
  return std::isfinite(v) ? ordered_json(std::strtod(Num(v).c_str(), nullptr))
                          : ordered_json(nullptr);
}

std::string Dump(const ordered_json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

ordered_json GoalJson(const control::Goal& goal) {
  ordered_json j = {{"kind", control::GoalKind(goal)}};
  std::visit(protocol::Overloaded{
                 [](const control::NoGoal&) {},
                 [&](const control::PeriodicGoal& g) { j["torque"] = TorqueJson(g.torque); },
                 [&](const control::SpeedHeadingGoal& g) {
                   j["speed"] = JsonNum(g.speed);
                   j["heading"] = JsonNum(g.heading);
                   j["Omega"] = JsonNum(g.Omega);
                   j["law"] =
                       g.law == control::HeadingLaw::kProportional ? "proportional" : "integral";
                   j["gain"] = JsonNum(g.gain);
                 },
                 [&](const control::PathGoal& g) {
                   j["path"] = PathJson(g.path);
                   j["speed"] = JsonNum(g.speed);
                   j["lookahead"] = JsonNum(g.lookahead);
                   j["Omega"] = JsonNum(g.Omega);
                   j["gain"] = JsonNum(g.gain);
                   j["end"] = g.end == control::PathEnd::kStop ? "stop" : "hold";
                 },
                 [&](const control::WellGoal& g) {
                   j["well"] = g.well;
                   j["Kp"] = JsonNum(g.Kp);
                   j["Kd"] = JsonNum(g.Kd);
                   j["tolerance"] = JsonNum(g.tolerance);
                   j["rate_tolerance"] = JsonNum(g.rate_tolerance);
                   j["resume"] = TorqueJson(g.resume);
                 },
             },
             goal);
  return j;
}

void AppendJson(std::string* out, double v) {
  if (!std::isfinite(v)) {
    *out += "null";
    return;
  }
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.10g", v);  // a JSON number: -?d[.d][e[+-]d]
  out->append(buf, static_cast<size_t>(n));
}

void AppendJson(std::string* out, const std::string& v) {
  const bool plain = std::all_of(
      v.begin(), v.end(), [](char c) { return c >= 0x20 && c < 0x7f && c != '"' && c != '\\'; });
  if (!plain) {  // escapes, non-ASCII, invalid UTF-8: as Dump does it
    *out += Dump(ordered_json(v));
    return;
  }
  *out += '"';
  *out += v;
  *out += '"';
}

void AppendJson(std::string* out, bool v) { *out += v ? "true" : "false"; }

void AppendJson(std::string* out, uint64_t v) { *out += std::to_string(v); }

void AppendJson(std::string* out, const std::vector<double>& v) {
  char sep = '[';
  for (double x : v) {
    *out += sep;
    sep = ',';
    AppendJson(out, x);
  }
  *out += sep == '[' ? "[]" : "]";
}

ordered_json FieldJson(const std::vector<double>& v) {
  ordered_json out = ordered_json::array();
  for (double x : v) out.push_back(JsonNum(x));
  return out;
}

ordered_json FieldJson(const models::ParamMap& values) {
  ordered_json out = ordered_json::object();
  for (const auto& [name, value] : values) out[name] = JsonNum(value);
  return out;
}

ordered_json FieldJson(const std::vector<std::pair<std::string, double>>& values) {
  ordered_json out = ordered_json::object();
  for (const auto& [name, value] : values) out[name] = JsonNum(value);
  return out;
}

}  // namespace sleigh::json
