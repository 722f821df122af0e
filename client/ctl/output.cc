#include "output.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "sleigh/models/model.h"

namespace sleigh::ctl {
namespace {

using nlohmann::ordered_json;

// %.10g; non-finite values are null in JSON and nan in CSV.
std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
// Rounded to 10 significant digits, printed by nlohmann as the shortest text for that value.
ordered_json JsonNum(double v) { return std::isfinite(v) ? ordered_json(std::strtod(Num(v).c_str(), nullptr)) : ordered_json(nullptr); }

// One line of JSON. Text from the wire (event texts, messages, names) may hold invalid UTF-8 (a
// server of another version, a foreign writer): replaced by U+FFFD instead of throwing.
std::string Dump(const ordered_json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

// Which state entries are periodic angles, from the model catalogue.
std::vector<bool> Periodic(const client::InstanceInfo& info) {
  std::vector<bool> out;
  for (const auto& m : models::Catalogue()) {
    if (m.id != info.model) continue;
    for (const auto& c : m.q) out.push_back(c.periodic);
    for (const auto& c : m.v) out.push_back(c.periodic);
  }
  return out;
}

}  // namespace

std::vector<std::string> StateColumns(const client::InstanceInfo& info) {
  std::vector<std::string> cols{"t"};
  for (const auto& n : info.StateNames()) cols.push_back(n);
  for (const char* extra : {"tau", "lambda", "energy"}) cols.push_back(extra);
  return cols;
}

std::vector<double> StateValues(const client::State& s, const client::InstanceInfo& info) {
  const std::vector<bool> periodic = Periodic(info);
  std::vector<double> v{s.t};
  for (size_t i = 0; i < s.x.size(); ++i)
    v.push_back(i < periodic.size() && periodic[i] ? models::WrapAngle(s.x[i]) : s.x[i]);
  v.push_back(s.tau);
  v.push_back(s.lambda);
  v.push_back(s.energy);
  return v;
}

std::string StateJson(const client::State& s, const client::InstanceInfo& info) {
  ordered_json j;
  j["id"] = s.id;
  j["server"] = info.server;
  j["seq"] = s.seq;
  const std::vector<std::string> cols = StateColumns(info);
  const std::vector<double> vals = StateValues(s, info);
  for (size_t i = 0; i < cols.size() && i < vals.size(); ++i) j[cols[i]] = JsonNum(vals[i]);
  j["mode"] = protocol::ToString(s.mode);
  j["status"] = protocol::ToString(s.status);
  return Dump(j);
}

std::string StateCsvRow(const client::State& s, const client::InstanceInfo& info) {
  std::string row;
  for (double v : StateValues(s, info)) row += (row.empty() ? "" : ",") + Num(v);
  return row;
}

std::string CommonCsvHeader() { return "id,server,seq,t,x,y,theta,tau,lambda,energy,mode,status"; }

std::string CommonCsvRow(const client::State& s, const std::string& server) {
  std::string row = s.id + "," + server + "," + std::to_string(s.seq) + "," + Num(s.t);
  for (int i = 0; i < 3; ++i) row += "," + Num(i == 2 ? models::WrapAngle(s.x[i]) : s.x[i]);
  row += "," + Num(s.tau) + "," + Num(s.lambda) + "," + Num(s.energy);
  return row + "," + protocol::ToString(s.mode) + "," + protocol::ToString(s.status);
}

std::string InstanceJson(const client::InstanceInfo& i) {
  ordered_json params = ordered_json::object();
  for (const auto& [name, value] : i.params) params[name] = JsonNum(value);
  ordered_json j;
  j["id"] = i.id;
  j["model"] = i.model;
  j["server"] = i.server;
  j["mode"] = protocol::ToString(i.mode);
  j["status"] = protocol::ToString(i.status);
  if (!i.status_reason.empty()) j["status_reason"] = i.status_reason;
  j["params"] = params;
  j["state"] = i.StateNames();
  j["actuated"] = i.actuated;
  j["torque_limit"] = JsonNum(i.torque_limit);
  j["command_timeout"] = JsonNum(i.command_timeout);
  j["spawned_at"] = JsonNum(i.spawned_at);
  return Dump(j);
}

std::string InstanceTable(const std::vector<client::InstanceInfo>& fleet) {
  char line[512];
  std::string out;
  std::snprintf(line, sizeof line, "%-16s %-14s %-16s %-14s %-8s %s\n", "ID", "MODEL", "SERVER", "MODE", "STATUS",
                "PARAMS");
  out += line;
  for (const auto& i : fleet) {
    std::string params;
    for (const auto& [name, value] : i.params) params += (params.empty() ? "" : ",") + name + "=" + Num(value);
    std::snprintf(line, sizeof line, "%-16s %-14s %-16s %-14s %-8s %s\n", i.id.c_str(), i.model.c_str(),
                  i.server.c_str(), protocol::ToString(i.mode), protocol::ToString(i.status), params.c_str());
    out += line;
  }
  return out;
}

std::string EventJson(const client::Event& e) {
  ordered_json j;
  j["server"] = e.server;
  j["seq"] = e.seq;
  j["sim_time"] = JsonNum(e.sim_time);
  j["wall_time"] = JsonNum(e.wall_time);
  j["severity"] = protocol::ToString(e.severity);
  j["kind"] = protocol::ToString(e.kind);
  j["code"] = protocol::ToString(e.code);
  j["id"] = e.id;
  j["text"] = e.text;
  return Dump(j);
}

std::string ServerJson(const client::ServerInfo& s) {
  ordered_json j;
  j["name"] = s.name;
  j["version"] = s.version;
  j["instances"] = s.instances;
  j["capacity"] = s.capacity;
  j["rate_hz"] = JsonNum(s.rate_hz);
  j["rtf"] = JsonNum(s.rtf);
  j["paused"] = s.paused;
  j["as_fast_as_possible"] = s.as_fast_as_possible;
  j["ticks"] = s.ticks;
  j["missed_ticks"] = s.missed_ticks;
  j["lateness_p50"] = JsonNum(s.lateness_p50);
  j["lateness_p99"] = JsonNum(s.lateness_p99);
  j["load"] = JsonNum(s.load);
  j["models"] = s.models;
  j["time_mode"] = protocol::ToString(s.time_mode);
  j["controllers"] = s.controllers;
  return Dump(j);
}

std::string ControllerJson(const client::ControllerReport& r) {
  const control::ControllerStatus& s = r.status;
  ordered_json plan = ordered_json::object();
  for (const auto& [name, value] : s.plan) plan[name] = JsonNum(value);
  ordered_json j;
  j["id"] = r.id;
  j["t"] = JsonNum(r.t);
  j["kind"] = s.kind;
  j["method"] = s.method;
  j["solved"] = s.solved;
  j["converged"] = s.converged;
  j["finished"] = s.finished;
  j["message"] = s.message;
  j["A"] = JsonNum(s.A);
  j["Omega"] = JsonNum(s.Omega);
  j["tau0"] = JsonNum(s.tau0);
  j["measured_speed"] = JsonNum(s.measured_speed);
  j["mean_heading"] = JsonNum(s.mean_heading);
  j["speed_error"] = JsonNum(s.speed_error);
  j["heading_error"] = JsonNum(s.heading_error);
  j["cross_track"] = JsonNum(s.cross_track);
  j["plan"] = plan;
  return Dump(j);
}

std::string WatchHeader() {
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %-14s %-13s %9s %9s %9s %7s %9s %8s %9s", "ID", "MODEL", "MODE", "t [s]", "x [m]",
                "y [m]", "theta", "v1", "tau", "energy");
  return line;
}

// v1: the first reduced velocity (u, the forward speed at the contact point, for every model).
std::string WatchRow(const client::State& s, const client::InstanceInfo& info) {
  char line[256];
  const double v1 = s.x.size() > s.nq ? s.x[s.nq] : 0.0;
  std::snprintf(line, sizeof line, "%-12s %-14s %-13s %9.2f %9.3f %9.3f %7.3f %9.4f %8.3f %9.4f\n", s.id.c_str(),
                info.model.c_str(), protocol::ToString(s.mode), s.t, s.x[0], s.x[1], models::WrapAngle(s.x[2]), v1, s.tau,
                s.energy);
  return line;
}

}  // namespace sleigh::ctl
