#include "sleigh/ctl/output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "sleigh/json/fields_json.h"
#include "sleigh/models/model.h"

namespace sleigh::ctl {
namespace {

// The protocol types' printer, shared with sleigh-web (sleigh/json/fields_json.h).
using json::Dump;
using json::FieldJson;
using json::FieldsJson;
using json::JsonNum;
using json::Num;
using json::ordered_json;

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

// The entry's fields, except that the state is listed by its names in State order ("state", in
// place of shape_names and velocity_names) and status_reason appears only in FAULT.
std::string InstanceJson(const client::InstanceInfo& i) {
  ordered_json j;
  client::InstanceInfo::VisitFields(i, [&](const std::string& name, const auto& field) {
    if (name == "shape_names")
      j["state"] = i.StateNames();
    else if (name == "velocity_names" || (name == "status_reason" && i.status_reason.empty()))
      return;
    else
      j[name] = FieldJson(field);
  });
  return Dump(j);
}

// The ID and SERVER columns are as wide as their longest entry (ids up to 63 characters, server
// names up to 31: a default name "sleighd-<host>-<pid>" is often over 16), at least 16.
std::string InstanceTable(const std::vector<client::InstanceInfo>& fleet) {
  int id_width = 16, server_width = 16;
  for (const auto& i : fleet) {
    id_width = std::max(id_width, static_cast<int>(i.id.size()));
    server_width = std::max(server_width, static_cast<int>(i.server.size()));
  }
  char line[1024];
  std::string out;
  std::snprintf(line, sizeof line, "%-*s %-14s %-*s %-14s %-8s ", id_width, "ID", "MODEL",
                server_width, "SERVER", "MODE", "STATUS");
  out += std::string(line) + "PARAMS\n";
  for (const auto& i : fleet) {
    std::string params;
    for (const auto& [name, value] : i.params)
      params += (params.empty() ? "" : ",") + name + "=" + Num(value);
    std::snprintf(line, sizeof line, "%-*s %-14s %-*s %-14s %-8s ", id_width, i.id.c_str(),
                  i.model.c_str(), server_width, i.server.c_str(), protocol::ToString(i.mode),
                  protocol::ToString(i.status));
    out += line + params + "\n";  // params unbounded by the buffer (32 entries)
  }
  return out;
}

template <class T>
std::string TopicJson(const T& sample) {
  return Dump(FieldsJson(sample));
}
// TopicJson<T> for every stream type (protocol::Streams), emitted here (see Client::Subscribe).
template <class... T>
constexpr auto TopicJsonEach(std::tuple<T...>*) {
  return std::make_tuple(&TopicJson<T>...);
}
extern const auto kTopicJsonEach = TopicJsonEach(static_cast<protocol::Streams*>(nullptr));

std::string EventJson(const client::Event& e) { return Dump(FieldsJson(e)); }
std::string ServerJson(const client::ServerInfo& s) { return Dump(FieldsJson(s)); }
std::string ControllerJson(const client::ControllerReport& r) { return Dump(FieldsJson(r)); }

std::string WatchHeader() {
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %-14s %-13s %9s %9s %9s %7s %9s %8s %9s", "ID", "MODEL",
                "MODE", "t [s]", "x [m]", "y [m]", "theta", "v1", "tau", "energy");
  return line;
}

namespace {

// `value` in a column of `width` characters: fixed with `decimals` when it fits, else in
// exponent form (1e300 in %f is 300 digits wide).
std::string Cell(double value, int width, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%*.*f", width, decimals, value);
  if (static_cast<int>(std::strlen(buf)) <= width) return buf;
  std::snprintf(buf, sizeof buf, "%*.*g", width, std::max(1, width - 7), value);
  return buf;
}

}  // namespace

// v1: the first reduced velocity (u, the forward speed at the contact point, for every model).
std::string WatchRow(const client::State& s, const client::InstanceInfo& info) {
  char line[256];
  const double v1 = s.x.size() > s.nq ? s.x[s.nq] : 0.0;
  std::snprintf(line, sizeof line, "%-12s %-14s %-13s %s %s %s %s %s %s %s\n", s.id.c_str(),
                info.model.c_str(), protocol::ToString(s.mode), Cell(s.t, 9, 2).c_str(),
                Cell(s.x[0], 9, 3).c_str(), Cell(s.x[1], 9, 3).c_str(),
                Cell(models::WrapAngle(s.x[2]), 7, 3).c_str(), Cell(v1, 9, 4).c_str(),
                Cell(s.tau, 8, 3).c_str(), Cell(s.energy, 9, 4).c_str());
  return line;
}

}  // namespace sleigh::ctl
