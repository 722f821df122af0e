#include "sleigh/server/checkpoint_json.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <variant>

#include "sleigh/protocol/overloaded.h"

namespace sleigh::server {
namespace {

using nlohmann::json;
using protocol::Overloaded;

constexpr const char* kFormatName = "sleigh-checkpoint";

[[noreturn]] void Fail(const std::string& field, const std::string& why) {
  throw CheckpointError(field + ": " + why);
}

// ---- Writing ---------------------------------------------------------------------------------

json Unset(double v) { return control::IsSet(v) ? json(v) : json(nullptr); }

json TorqueJson(const control::PeriodicTorque& p) {
  return {{"A", p.A},
          {"Omega", p.Omega},
          {"tau0", p.tau0},
          {"phi", p.phi},
          {"wave", p.wave == control::Wave::kSin ? "sin" : "cos"}};
}

json PathJson(const control::Path& path) {
  return std::visit(
      Overloaded{
          [](const control::LinePath& l) -> json {
            return {{"type", "line"}, {"x0", l.x0}, {"y0", l.y0}, {"direction", l.direction}};
          },
          [](const control::CirclePath& c) -> json {
            return {{"type", "circle"},
                    {"cx", c.cx},
                    {"cy", c.cy},
                    {"radius", c.radius},
                    {"clockwise", c.clockwise}};
          },
          [](const control::WaypointPath& w) -> json {
            json points = json::array();
            for (const auto& p : w.points) points.push_back({p[0], p[1]});
            return {{"type", "waypoints"}, {"points", points}};
          },
      },
      path);
}

json GoalJson(const control::Goal& goal) {
  json j = std::visit(
      Overloaded{
          [](const control::NoGoal&) -> json { return json::object(); },
          [](const control::PeriodicGoal& g) -> json {
            return {{"torque", TorqueJson(g.torque)}};
          },
          [](const control::SpeedHeadingGoal& g) -> json {
            return {{"speed", g.speed},
                    {"heading", Unset(g.heading)},
                    {"Omega", g.Omega},
                    {"law", g.law == control::HeadingLaw::kIntegral ? "integral" : "proportional"},
                    {"gain", Unset(g.gain)}};
          },
          [](const control::PathGoal& g) -> json {
            return {{"path", PathJson(g.path)},
                    {"speed", g.speed},
                    {"lookahead", g.lookahead},
                    {"Omega", g.Omega},
                    {"gain", Unset(g.gain)},
                    {"end", g.end == control::PathEnd::kStop ? "stop" : "hold"}};
          },
          [](const control::WellGoal& g) -> json {
            return {{"well", g.well},
                    {"Kp", Unset(g.Kp)},
                    {"Kd", Unset(g.Kd)},
                    {"tolerance", g.tolerance},
                    {"rate_tolerance", Unset(g.rate_tolerance)},
                    {"resume", TorqueJson(g.resume)}};
          },
      },
      goal);
  j["kind"] = control::GoalKind(goal);
  return j;
}

json InstanceJson(const InstanceRecord& r) {
  json params = json::object();
  for (const auto& [name, value] : r.params) params[name] = value;
  return {{"id", r.id},
          {"model", r.model},
          {"params", params},
          {"torque_limit", r.torque_limit},
          {"command_timeout", r.command_timeout},
          {"integrator",
           {{"rtol", r.integrator.rtol},
            {"atol", r.integrator.atol},
            {"method", r.integrator.method == sim::Method::kBdf ? "bdf" : "adams"},
            {"max_steps", r.integrator.max_steps_per_call},
            {"max_step", r.integrator.max_step}}},
          {"spawned_at", r.spawned_at},
          {"x0", r.x0},
          {"t", r.t},
          {"x", r.x},
          {"mode", protocol::ToString(r.mode)},
          {"held_torque", r.held_torque},
          {"torque_source", r.torque_source == TorqueSource::kTopic ? "topic" : "request"},
          {"goal", GoalJson(r.goal)},
          {"plan_t0", r.plan_t0},
          {"restarted_at", r.restarted_at ? json(*r.restarted_at) : json(nullptr)},
          {"status", protocol::ToString(r.status)},
          {"fault_reason", r.fault_reason}};
}

// ---- Reading ---------------------------------------------------------------------------------

// One JSON object with exactly the keys `keys` (all required, no others); typed getters name
// the field in every error.
class Object {
 public:
  Object(const json& j, std::string field, std::initializer_list<const char*> keys)
      : j_(j), field_(std::move(field)) {
    if (!j.is_object()) Fail(field_, "must be an object");
    for (const char* k : keys)
      if (!j.contains(k)) Fail(Field(k), "missing");
    if (j.size() != keys.size())
      for (const auto& item : j.items()) {
        bool known = false;
        for (const char* k : keys) known = known || item.key() == k;
        if (!known) Fail(Field(item.key()), "unknown key");
      }
  }
  std::string Field(const std::string& key) const {
    return field_.empty() ? key : field_ + "." + key;
  }
  const json& At(const char* key) const { return j_.at(key); }
  double Number(const char* key) const { return NumberOf(At(key), Field(key)); }
  // null: unset (control::kUnset).
  double NumberOrUnset(const char* key) const {
    return At(key).is_null() ? control::kUnset : Number(key);
  }
  std::string String(const char* key) const {
    if (!At(key).is_string()) Fail(Field(key), "must be a string");
    return At(key).get<std::string>();
  }
  bool Boolean(const char* key) const {
    if (!At(key).is_boolean()) Fail(Field(key), "must be true or false");
    return At(key).get<bool>();
  }
  uint64_t Unsigned(const char* key) const {
    if (!At(key).is_number_unsigned()) Fail(Field(key), "must be a non-negative integer");
    return At(key).get<uint64_t>();
  }
  long Integer(const char* key, long lo, long hi) const {
    const json& v = At(key);
    if (!v.is_number_integer()) Fail(Field(key), "must be an integer");
    const bool in_range = v.is_number_unsigned()
                              ? v.get<uint64_t>() <= static_cast<uint64_t>(hi) &&
                                    v.get<uint64_t>() >= static_cast<uint64_t>(std::max(lo, 0L))
                              : v.get<int64_t>() >= lo && v.get<int64_t>() <= hi;
    if (!in_range) Fail(Field(key), "must be in " + std::to_string(lo) + ".." + std::to_string(hi));
    return static_cast<long>(v.get<int64_t>());
  }
  std::vector<double> Numbers(const char* key) const {
    if (!At(key).is_array()) Fail(Field(key), "must be an array of numbers");
    std::vector<double> out;
    for (size_t i = 0; i < At(key).size(); ++i)
      out.push_back(NumberOf(At(key)[i], Field(key) + "[" + std::to_string(i) + "]"));
    return out;
  }
  // One of `names`; returns its index.
  int OneOf(const char* key, std::initializer_list<const char*> names) const {
    const std::string s = String(key);
    int i = 0;
    std::string list;
    for (const char* n : names) {
      if (s == n) return i;
      list += (list.empty() ? "" : ", ") + std::string(n);
      ++i;
    }
    Fail(Field(key), "'" + s + "' is not one of " + list);
  }

  static double NumberOf(const json& v, const std::string& field) {
    if (!v.is_number()) Fail(field, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(field, "must be finite");
    return d;
  }

 private:
  const json& j_;
  std::string field_;
};

control::PeriodicTorque TorqueOf(const json& j, const std::string& field) {
  const Object o(j, field, {"A", "Omega", "tau0", "phi", "wave"});
  control::PeriodicTorque p;
  p.A = o.Number("A");
  p.Omega = o.Number("Omega");
  p.tau0 = o.Number("tau0");
  p.phi = o.Number("phi");
  p.wave = o.OneOf("wave", {"sin", "cos"}) == 0 ? control::Wave::kSin : control::Wave::kCos;
  return p;
}

control::Path PathOf(const json& j, const std::string& field) {
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    Fail(field + ".type", "must be a string");
  const std::string type = j["type"].get<std::string>();
  if (type == "line") {
    const Object o(j, field, {"type", "x0", "y0", "direction"});
    return control::LinePath{o.Number("x0"), o.Number("y0"), o.Number("direction")};
  }
  if (type == "circle") {
    const Object o(j, field, {"type", "cx", "cy", "radius", "clockwise"});
    return control::CirclePath{o.Number("cx"), o.Number("cy"), o.Number("radius"),
                               o.Boolean("clockwise")};
  }
  if (type == "waypoints") {
    const Object o(j, field, {"type", "points"});
    if (!o.At("points").is_array()) Fail(o.Field("points"), "must be an array of [x, y]");
    control::WaypointPath w;
    for (size_t i = 0; i < o.At("points").size(); ++i) {
      const json& p = o.At("points")[i];
      const std::string f = o.Field("points") + "[" + std::to_string(i) + "]";
      if (!p.is_array() || p.size() != 2) Fail(f, "must be [x, y]");
      w.points.push_back({Object::NumberOf(p[0], f + "[0]"), Object::NumberOf(p[1], f + "[1]")});
    }
    return w;
  }
  Fail(field + ".type", "'" + type + "' is not one of line, circle, waypoints");
}

control::Goal GoalOf(const json& j, const std::string& field) {
  if (!j.is_object() || !j.contains("kind") || !j["kind"].is_string())
    Fail(field + ".kind", "must be a string");
  const std::string kind = j["kind"].get<std::string>();
  if (kind == "none") {
    const Object o(j, field, {"kind"});
    return control::NoGoal{};
  }
  if (kind == "periodic") {
    const Object o(j, field, {"kind", "torque"});
    return control::PeriodicGoal{TorqueOf(o.At("torque"), o.Field("torque"))};
  }
  if (kind == "speed_heading") {
    const Object o(j, field, {"kind", "speed", "heading", "Omega", "law", "gain"});
    control::SpeedHeadingGoal g;
    g.speed = o.Number("speed");
    g.heading = o.NumberOrUnset("heading");
    g.Omega = o.Number("Omega");
    g.law = o.OneOf("law", {"proportional", "integral"}) == 0 ? control::HeadingLaw::kProportional
                                                              : control::HeadingLaw::kIntegral;
    g.gain = o.NumberOrUnset("gain");
    return g;
  }
  if (kind == "path") {
    const Object o(j, field, {"kind", "path", "speed", "lookahead", "Omega", "gain", "end"});
    control::PathGoal g;
    g.path = PathOf(o.At("path"), o.Field("path"));
    g.speed = o.Number("speed");
    g.lookahead = o.Number("lookahead");
    g.Omega = o.Number("Omega");
    g.gain = o.NumberOrUnset("gain");
    g.end = o.OneOf("end", {"stop", "hold"}) == 0 ? control::PathEnd::kStop
                                                  : control::PathEnd::kHoldHeading;
    return g;
  }
  if (kind == "well") {
    const Object o(j, field, {"kind", "well", "Kp", "Kd", "tolerance", "rate_tolerance", "resume"});
    control::WellGoal g;
    g.well = static_cast<int>(o.Integer("well", 0, 1));
    g.Kp = o.NumberOrUnset("Kp");
    g.Kd = o.NumberOrUnset("Kd");
    g.tolerance = o.Number("tolerance");
    g.rate_tolerance = o.NumberOrUnset("rate_tolerance");
    g.resume = TorqueOf(o.At("resume"), o.Field("resume"));
    return g;
  }
  Fail(field + ".kind", "'" + kind + "' is not a goal kind");
}

InstanceRecord InstanceOf(const json& j, const std::string& field) {
  const Object o(j, field,
                 {"id", "model", "params", "torque_limit", "command_timeout", "integrator",
                  "spawned_at", "x0", "t", "x", "mode", "held_torque", "torque_source", "goal",
                  "plan_t0", "restarted_at", "status", "fault_reason"});
  InstanceRecord r;
  r.id = o.String("id");
  r.model = o.String("model");
  if (!o.At("params").is_object()) Fail(o.Field("params"), "must be an object");
  for (const auto& item : o.At("params").items())
    r.params[item.key()] = Object::NumberOf(item.value(), o.Field("params") + "." + item.key());
  r.torque_limit = o.Number("torque_limit");
  r.command_timeout = o.Number("command_timeout");
  const Object in(o.At("integrator"), o.Field("integrator"),
                  {"rtol", "atol", "method", "max_steps", "max_step"});
  r.integrator.rtol = in.Number("rtol");
  r.integrator.atol = in.Number("atol");
  r.integrator.method =
      in.OneOf("method", {"adams", "bdf"}) == 0 ? sim::Method::kAdams : sim::Method::kBdf;
  r.integrator.max_steps_per_call = in.Integer("max_steps", 1, std::numeric_limits<int32_t>::max());
  r.integrator.max_step = in.Number("max_step");
  r.spawned_at = o.Number("spawned_at");
  r.x0 = o.Numbers("x0");
  r.t = o.Number("t");
  r.x = o.Numbers("x");
  r.mode = static_cast<protocol::ControlMode>(
      o.OneOf("mode", {"none", "external", "periodic", "speed_heading", "path", "well"}));
  static_assert(protocol::kControlModeCount == 6, "a name per control mode above");
  r.held_torque = o.Number("held_torque");
  r.torque_source = o.OneOf("torque_source", {"request", "topic"}) == 0 ? TorqueSource::kRequest
                                                                        : TorqueSource::kTopic;
  r.goal = GoalOf(o.At("goal"), o.Field("goal"));
  r.plan_t0 = o.Number("plan_t0");
  if (!o.At("restarted_at").is_null()) r.restarted_at = o.Number("restarted_at");
  r.status = o.OneOf("status", {"running", "fault"}) == 0 ? protocol::InstanceStatus::kRunning
                                                          : protocol::InstanceStatus::kFault;
  r.fault_reason = o.String("fault_reason");
  return r;
}

}  // namespace

std::string EncodeCheckpoint(const FleetCheckpoint& c) {
  json instances = json::array();
  for (const auto& r : c.instances) instances.push_back(InstanceJson(r));
  const json j = {{"format", kFormatName},
                  {"version", FleetCheckpoint::kFormatVersion},
                  {"server", c.server},
                  {"tick", c.tick},
                  {"sim_time", c.sim_time},
                  {"pace",
                   {{"rate_hz", c.rate_hz},
                    {"rtf", c.rtf},
                    {"time_mode", protocol::ToString(c.time_mode)},
                    {"paused", c.paused}}},
                  {"instances", instances}};
  return j.dump() + "\n";
}

FleetCheckpoint DecodeCheckpoint(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    Fail("checkpoint", std::string("not valid JSON (a damaged file): ") + e.what());
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormatName)
    Fail("format",
         std::string("not a sleigh checkpoint (\"format\" must be \"") + kFormatName + "\")");
  if (!j.contains("version") || !j["version"].is_number_unsigned())
    Fail("version", "must be a non-negative integer");
  const uint64_t version = j["version"].get<uint64_t>();
  if (version > static_cast<uint64_t>(FleetCheckpoint::kFormatVersion))
    Fail("version",
         std::to_string(version) + " is newer than this sleighd reads (" +
             std::to_string(FleetCheckpoint::kFormatVersion) +
             "); run the sleighd that wrote it, or move the state directory away to start empty");
  if (version < 1) Fail("version", "0 is not a checkpoint version");
  const Object o(j, "", {"format", "version", "server", "tick", "sim_time", "pace", "instances"});
  FleetCheckpoint c;
  c.server = o.String("server");
  c.tick = o.Unsigned("tick");
  c.sim_time = o.Number("sim_time");
  const Object pace(o.At("pace"), "pace", {"rate_hz", "rtf", "time_mode", "paused"});
  c.rate_hz = pace.Number("rate_hz");
  c.rtf = pace.Number("rtf");
  c.time_mode = static_cast<protocol::TimeMode>(
      1 + pace.OneOf("time_mode", {"realtime", "as_fast_as_possible", "lockstep", "synchronous"}));
  c.paused = pace.Boolean("paused");
  if (!o.At("instances").is_array()) Fail("instances", "must be an array");
  for (size_t i = 0; i < o.At("instances").size(); ++i)
    c.instances.push_back(InstanceOf(o.At("instances")[i], "instances[" + std::to_string(i) + "]"));
  return c;
}

}  // namespace sleigh::server
