#include "sleigh/server/config_json.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <vector>

#include "sleigh/control/goal_grammar.h"
#include "sleigh/protocol/text.h"
#include "sleigh/server/fleet.h"
#include "sleigh/server/instance.h"

namespace sleigh::server {

ConfigError::ConfigError(const std::string& message)
    : std::runtime_error(
          message.size() > kMaxMessage
              ? message.substr(0, protocol::Utf8PrefixLength(message, kMaxMessage - 3)) + "..."
              : message) {}

namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& field, const std::string& why) {
  throw ConfigError(field + ": " + why);
}

constexpr size_t kMaxConfigBytes = 1 << 20;  // a config is a small object; /dev/zero has no end

// Where the parser is, as a field path ("fleet[1].params.m"), and the keys seen in each open
// object: the parser's callback keeps it, so that a duplicate key and a number that overflows a
// double (nlohmann throws out_of_range.406 from its lexer) are reported with their field.
class PathTracker {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        frames_.push_back({false, 0, "", {}});
        break;
      case json::parse_event_t::array_start:
        frames_.push_back({true, 0, "", {}});
        break;
      case json::parse_event_t::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second) Fail(Path(), "duplicate key");
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        Next();
        break;
      case json::parse_event_t::value:
        Next();
        break;
    }
    return true;
  }
  // The field being read, e.g. "fleet[0].params.c"; "config" at the top.
  std::string Path() const {
    std::string path;
    for (const Frame& f : frames_) {
      if (f.array)
        path += "[" + std::to_string(f.index) + "]";
      else if (!f.key.empty())
        path += (path.empty() ? "" : ".") + f.key;
    }
    return path.empty() ? "config" : path;
  }

 private:
  struct Frame {
    bool array;
    size_t index;     // arrays: the element being read
    std::string key;  // objects: the key being read
    std::set<std::string> keys;
  };
  void Next() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::vector<Frame> frames_;
};

void RequireObject(const json& j, const std::string& field,
                   std::initializer_list<const char*> known) {
  if (!j.is_object()) Fail(field.empty() ? "config" : field, "must be an object");
  for (const auto& [key, value] : j.items()) {
    bool ok = false;
    std::string list;
    for (const char* k : known) {
      ok = ok || key == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!ok) Fail((field.empty() ? "" : field + ".") + key, "unknown key (known: " + list + ")");
  }
}

std::string Join(const std::string& field, const char* key) {
  return field.empty() ? key : field + "." + key;
}

double Number(const json& j, const std::string& field) {
  if (!j.is_number()) Fail(field, "must be a number");
  return j.get<double>();
}
// An integer in [lo, hi], range-checked before any narrowing (4294967297 must not become 1).
// nlohmann keeps non-negative integers as unsigned 64-bit, negative ones as signed.
long Integer(const json& j, const std::string& field, long lo = std::numeric_limits<long>::min(),
             long hi = std::numeric_limits<long>::max()) {
  if (!j.is_number_integer()) Fail(field, "must be an integer");
  bool in_range = false;
  long value = 0;
  if (j.is_number_unsigned()) {
    const uint64_t u = j.get<uint64_t>();
    in_range =
        hi >= 0 && u <= static_cast<uint64_t>(hi) && (lo <= 0 || u >= static_cast<uint64_t>(lo));
    if (in_range) value = static_cast<long>(u);
  } else {
    const int64_t i = j.get<int64_t>();
    in_range = i >= lo && i <= hi;
    if (in_range) value = static_cast<long>(i);
  }
  if (!in_range)
    Fail(field, "must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
                    ", got " + j.dump());
  return value;
}
// An integer that fits an int (the range check of the field's meaning comes later, in Validate).
int Int(const json& j, const std::string& field) {
  return static_cast<int>(
      Integer(j, field, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
}
bool Boolean(const json& j, const std::string& field) {
  if (!j.is_boolean()) Fail(field, "must be true or false");
  return j.get<bool>();
}
std::string String(const json& j, const std::string& field) {
  if (!j.is_string()) Fail(field, "must be a string");
  return j.get<std::string>();
}
models::ParamMap Values(const json& j, const std::string& field) {
  if (!j.is_object()) Fail(field, "must be an object of name: number");
  models::ParamMap out;
  for (const auto& [key, value] : j.items()) out[key] = Number(value, field + "." + key);
  return out;
}

// Calls f(value, field) when `key` is present.
template <class F>
void If(const json& j, const std::string& field, const char* key, F f) {
  if (j.contains(key)) f(j.at(key), Join(field, key));
}

InstanceSpec ParseInstance(const json& j, const std::string& field) {
  RequireObject(j, field,
                {"id", "model", "params", "init", "torque_limit", "command_timeout", "rtol", "atol",
                 "max_steps", "goal"});
  InstanceSpec s;
  if (!j.contains("model")) Fail(field + ".model", "is required");
  s.model = String(j.at("model"), field + ".model");
  If(j, field, "id", [&](const json& v, const std::string& f) { s.id = String(v, f); });
  If(j, field, "params", [&](const json& v, const std::string& f) { s.params = Values(v, f); });
  If(j, field, "init", [&](const json& v, const std::string& f) { s.init = Values(v, f); });
  If(j, field, "torque_limit",
     [&](const json& v, const std::string& f) { s.torque_limit = Number(v, f); });
  If(j, field, "command_timeout",
     [&](const json& v, const std::string& f) { s.command_timeout = Number(v, f); });
  If(j, field, "rtol", [&](const json& v, const std::string& f) { s.rtol = Number(v, f); });
  If(j, field, "atol", [&](const json& v, const std::string& f) { s.atol = Number(v, f); });
  If(j, field, "max_steps",
     [&](const json& v, const std::string& f) { s.max_steps = Integer(v, f); });
  If(j, field, "goal", [&](const json& v, const std::string& f) {
    try {
      s.goal = control::ParseGoal(String(v, f),
                                  f);    // messages begin with the field, e.g. "fleet[1].goal"
    } catch (const std::exception& e) {  // UsageError or ParameterError, one line
      throw ConfigError(e.what());
    }
  });
  return s;
}

}  // namespace

protocol::TimeMode TimeModeOf(const std::string& text, const std::string& field) {
  if (text == "realtime") return protocol::TimeMode::kRealtime;
  if (text == "lockstep") return protocol::TimeMode::kLockstep;
  if (text == "synchronous") return protocol::TimeMode::kSynchronous;
  Fail(field, "must be realtime, lockstep or synchronous, got '" + text + "'");
}

ServerConfig ParseConfig(const std::string& text, const std::string& base_dir) {
  json j;
  PathTracker tracker;
  try {
    j = json::parse(text, [&tracker](int depth, json::parse_event_t event, json& parsed) {
      return tracker(depth, event, parsed);
    });
  } catch (const json::parse_error& e) {
    throw ConfigError(std::string("not valid JSON: ") + e.what());
  } catch (const json::out_of_range&) {
    Fail(tracker.Path(), "number out of range (beyond +-1.8e308)");
  }
  RequireObject(j, "",
                {"name", "rate_hz", "rtf", "as_fast_as_possible", "time_mode", "lockstep_timeout",
                 "paused", "state_decimation", "status_decimation", "capacity", "defaults", "dds",
                 "security", "fleet", "state_dir", "checkpoint_period"});
  ServerConfig c;
  If(j, "", "name", [&](const json& v, const std::string& f) { c.name = String(v, f); });
  If(j, "", "rate_hz", [&](const json& v, const std::string& f) { c.rate_hz = Number(v, f); });
  If(j, "", "rtf", [&](const json& v, const std::string& f) { c.rtf = Number(v, f); });
  If(j, "", "as_fast_as_possible",
     [&](const json& v, const std::string& f) { c.as_fast_as_possible = Boolean(v, f); });
  If(j, "", "time_mode",
     [&](const json& v, const std::string& f) { c.time_mode = TimeModeOf(String(v, f), f); });
  If(j, "", "lockstep_timeout",
     [&](const json& v, const std::string& f) { c.lockstep_timeout = Number(v, f); });
  If(j, "", "paused", [&](const json& v, const std::string& f) { c.start_paused = Boolean(v, f); });
  If(j, "", "state_decimation",
     [&](const json& v, const std::string& f) { c.state_decimation = Int(v, f); });
  If(j, "", "status_decimation",
     [&](const json& v, const std::string& f) { c.status_decimation = Int(v, f); });
  If(j, "", "capacity", [&](const json& v, const std::string& f) { c.capacity = Int(v, f); });
  If(j, "", "defaults", [&](const json& d, const std::string& f) {
    RequireObject(d, f, {"torque_limit", "command_timeout", "rtol", "atol", "max_steps"});
    If(d, f, "torque_limit",
       [&](const json& v, const std::string& g) { c.defaults.torque_limit = Number(v, g); });
    If(d, f, "command_timeout",
       [&](const json& v, const std::string& g) { c.defaults.command_timeout = Number(v, g); });
    If(d, f, "rtol",
       [&](const json& v, const std::string& g) { c.defaults.integrator.rtol = Number(v, g); });
    If(d, f, "atol",
       [&](const json& v, const std::string& g) { c.defaults.integrator.atol = Number(v, g); });
    If(d, f, "max_steps", [&](const json& v, const std::string& g) {
      c.defaults.integrator.max_steps_per_call = Integer(v, g);
    });
  });
  If(j, "", "dds", [&](const json& d, const std::string& f) {
    RequireObject(d, f, {"domain", "config"});
    If(d, f, "domain", [&](const json& v, const std::string& g) { c.domain = Int(v, g); });
    If(d, f, "config", [&](const json& v, const std::string& g) {
      c.dds_config = String(v, g);
      if (!c.dds_config.empty() && c.dds_config[0] != '/' &&
          c.dds_config.rfind("file://", 0) != 0 && c.dds_config[0] != '<')
        c.dds_config = base_dir + "/" + c.dds_config;
    });
  });
  If(j, "", "state_dir", [&](const json& v, const std::string& f) {
    c.state_dir = String(v, f);
    if (!c.state_dir.empty() && c.state_dir[0] != '/') c.state_dir = base_dir + "/" + c.state_dir;
  });
  If(j, "", "checkpoint_period",
     [&](const json& v, const std::string& f) { c.checkpoint_period = Number(v, f); });
  If(j, "", "security", [&](const json& d, const std::string& f) {
    RequireObject(d, f, {"dir"});
    If(d, f, "dir", [&](const json& v, const std::string& g) {
      c.security_dir = String(v, g);
      if (!c.security_dir.empty() && c.security_dir[0] != '/')
        c.security_dir = base_dir + "/" + c.security_dir;
    });
  });
  If(j, "", "fleet", [&](const json& v, const std::string& f) {
    if (!v.is_array()) Fail(f, "must be an array");
    for (size_t i = 0; i < v.size(); ++i)
      c.fleet.push_back(ParseInstance(v[i], f + "[" + std::to_string(i) + "]"));
  });
  try {
    Validate(c);
  } catch (const models::ParameterError& e) {
    Fail(e.name(), Reason(e));
  }
  CheckFleet(c);
  return c;
}

ServerConfig LoadConfig(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot be read");
  // At most one byte past the bound: enough to know the file is too large.
  std::string text(kMaxConfigBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > kMaxConfigBytes)
    throw ConfigError(path + ": larger than 1 MiB; a config is a small JSON object");
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  try {
    return ParseConfig(text, dir);
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

void CheckFleet(const ServerConfig& config) {
  std::set<std::string> ids;
  for (size_t i = 0; i < config.fleet.size(); ++i) {
    const InstanceSpec& spec = config.fleet[i];
    const std::string field = "fleet[" + std::to_string(i) + "]";
    try {
      if (!spec.id.empty()) {
        ValidateId(spec.id);
        if (!ids.insert(spec.id).second)
          Fail(field + ".id", "'" + spec.id + "' appears twice in the fleet");
      }
      Instance probe(spec.id.empty() ? "probe" : spec.id, spec, config.defaults, 0.0, 0.0);
      probe.SetGoal(spec.goal, 0.0);
    } catch (const CommandError& e) {
      throw ConfigError(field + "." + e.what());
    }
  }
}

}  // namespace sleigh::server
