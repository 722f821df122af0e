// sleigh/events, sleigh/clock, sleigh/controller, sleigh/servers.
#include "sequences.h"

namespace sleigh::wire {

constexpr size_t kMaxModels = 64;      // ServerInfo.models: sequence<BoundedName, 64>
constexpr size_t kMaxPlanValues = 32;  // NamedValues

void ToWire(const protocol::Event& in, WireBuffer<protocol::Event>* out) {
  sleigh_Event& e = out->sample;
  e = sleigh_Event{};
  CopyBounded(e.server, in.server);
  e.seq = in.seq;
  e.sim_time = in.sim_time;
  e.wall_time = in.wall_time;
  e.severity = static_cast<sleigh_Severity>(in.severity);
  e.kind = static_cast<sleigh_EventKind>(in.kind);
  e.code = static_cast<sleigh_ErrorCode>(in.code);
  CopyBounded(e.id, in.id);
  CopyBounded(e.text, in.text);
}

protocol::Event FromWire(const sleigh_Event& e) {
  protocol::Event out;
  out.server = e.server;
  out.seq = e.seq;
  out.sim_time = e.sim_time;
  out.wall_time = e.wall_time;
  out.severity = static_cast<protocol::Severity>(RawEnum(e.severity));
  out.kind = static_cast<protocol::EventKind>(RawEnum(e.kind));
  out.code = static_cast<protocol::ErrorCode>(RawEnum(e.code));
  out.id = e.id;
  out.text = e.text;
  return out;
}

void ToWire(const protocol::Clock& in, WireBuffer<protocol::Clock>* out) {
  sleigh_Clock& c = out->sample;
  c = sleigh_Clock{};
  CopyBounded(c.server, in.server);
  c.tick = in.tick;
  c.sim_time = in.sim_time;
  c.wall_time = in.wall_time;
  c.rate_hz = in.rate_hz;
  c.rtf = in.rtf;
  c.paused = in.paused;
  c.as_fast_as_possible = in.as_fast_as_possible;
  c.missed_ticks = in.missed_ticks;
  c.lateness = in.lateness;
}

protocol::Clock FromWire(const sleigh_Clock& c) {
  protocol::Clock out;
  out.server = c.server;
  out.tick = c.tick;
  out.sim_time = c.sim_time;
  out.wall_time = c.wall_time;
  out.rate_hz = c.rate_hz;
  out.rtf = c.rtf;
  out.paused = c.paused;
  out.as_fast_as_possible = c.as_fast_as_possible;
  out.missed_ticks = c.missed_ticks;
  out.lateness = c.lateness;
  return out;
}

void ToWire(const std::string& id, double t, const control::ControllerStatus& in,
            WireBuffer<protocol::ControllerReport>* out) {
  sleigh_ControllerStatus& s = out->sample;
  s = sleigh_ControllerStatus{};
  CopyBounded(s.id, id);
  s.t = t;
  CopyBounded(s.kind, in.kind);
  CopyBounded(s.method, in.method);
  s.solved = in.solved;
  s.converged = in.converged;
  s.finished = in.finished;
  CopyBounded(s.message, in.message);
  s.A = in.A;
  s.Omega = in.Omega;
  s.tau0 = in.tau0;
  out->plan.clear();
  for (const auto& [name, value] : in.plan) {
    if (out->plan.size() == kMaxPlanValues) break;
    sleigh_NamedValue v{};
    CopyBounded(v.name, name);
    v.value = value;
    out->plan.push_back(v);
  }
  s.plan = View(out->plan);
  s.measured_speed = in.measured_speed;
  s.speed_error = in.speed_error;
  s.heading_error = in.heading_error;
  s.cross_track = in.cross_track;
  s.mean_heading = in.mean_heading;
}

protocol::ControllerReport FromWire(const sleigh_ControllerStatus& c) {
  protocol::ControllerReport out;
  out.id = c.id;
  out.t = c.t;
  control::ControllerStatus& s = out.status;
  s.kind = c.kind;
  s.method = c.method;
  s.solved = c.solved;
  s.converged = c.converged;
  s.finished = c.finished;
  s.message = c.message;
  s.A = c.A;
  s.Omega = c.Omega;
  s.tau0 = c.tau0;
  for (uint32_t k = 0; k < c.plan._length; ++k)
    s.plan.emplace_back(c.plan._buffer[k].name, c.plan._buffer[k].value);
  s.measured_speed = c.measured_speed;
  s.speed_error = c.speed_error;
  s.heading_error = c.heading_error;
  s.cross_track = c.cross_track;
  s.mean_heading = c.mean_heading;
  return out;
}

void ToWire(const protocol::ServerInfo& in, WireBuffer<protocol::ServerInfo>* out) {
  sleigh_ServerInfo& s = out->sample;
  s = sleigh_ServerInfo{};
  CopyBounded(s.name, in.name);
  CopyBounded(s.version, in.version);
  s.instances = in.instances;
  s.capacity = in.capacity;
  s.rate_hz = in.rate_hz;
  s.rtf = in.rtf;
  s.paused = in.paused;
  s.as_fast_as_possible = in.as_fast_as_possible;
  s.ticks = in.ticks;
  s.missed_ticks = in.missed_ticks;
  s.lateness_p50 = in.lateness_p50;
  s.lateness_p99 = in.lateness_p99;
  s.load = in.load;
  s.models =
      detail::NamesView<dds_sequence_sleigh_BoundedName>(in.models, kMaxModels, &out->models);
  s.time_mode = static_cast<sleigh_TimeMode>(in.time_mode);
  s.controllers = in.controllers;
}

protocol::ServerInfo FromWire(const sleigh_ServerInfo& s) {
  protocol::ServerInfo out;
  out.name = s.name;
  out.version = s.version;
  out.instances = s.instances;
  out.capacity = s.capacity;
  out.rate_hz = s.rate_hz;
  out.rtf = s.rtf;
  out.paused = s.paused;
  out.as_fast_as_possible = s.as_fast_as_possible;
  out.ticks = s.ticks;
  out.missed_ticks = s.missed_ticks;
  out.lateness_p50 = s.lateness_p50;
  out.lateness_p99 = s.lateness_p99;
  out.load = s.load;
  out.models = detail::Names(s.models);
  out.time_mode = static_cast<protocol::TimeMode>(RawEnum(s.time_mode));
  out.controllers = s.controllers;
  return out;
}

}  // namespace sleigh::wire
