#include "convert.h"

#include "sleigh/wire/goal_wire.h"

namespace sleigh::client::detail {
namespace {

static_assert(static_cast<int>(ErrorCode::kInternal) == sleigh_ERR_INTERNAL);
static_assert(static_cast<int>(ControlMode::kWell) == sleigh_MODE_WELL);
static_assert(static_cast<int>(EventKind::kWorldChanged) == sleigh_EV_WORLD_CHANGED);
static_assert(static_cast<int>(EventKind::kTorqueSaturated) == sleigh_EV_TORQUE_SATURATED);

std::vector<std::string> Names(const dds_sequence_sleigh_BoundedName& seq) {
  std::vector<std::string> out;
  for (uint32_t i = 0; i < seq._length; ++i) out.emplace_back(seq._buffer[i]);
  return out;
}

}  // namespace

State FromWire(const sleigh_State& s) {
  State out;
  out.id = s.id;
  out.seq = s.seq;
  out.t = s.t;
  out.x.reserve(3 + s.shape._length + s.velocity._length);
  out.x = {s.x, s.y, s.theta};
  out.x.insert(out.x.end(), s.shape._buffer, s.shape._buffer + s.shape._length);
  out.nq = out.x.size();
  out.x.insert(out.x.end(), s.velocity._buffer, s.velocity._buffer + s.velocity._length);
  out.tau = s.tau;
  out.lambda = s.lambda;
  out.energy = s.energy;
  out.mode = static_cast<ControlMode>(s.mode);
  out.status = static_cast<InstanceStatus>(s.status);
  return out;
}

InstanceInfo FromWire(const sleigh_InstanceInfo& i) {
  InstanceInfo out;
  out.id = i.id;
  out.model = i.model;
  out.server = i.server;
  out.mode = static_cast<ControlMode>(i.mode);
  out.status = static_cast<InstanceStatus>(i.status);
  out.status_reason = i.status_reason;
  for (uint32_t k = 0; k < i.params._length; ++k) out.params[i.params._buffer[k].name] = i.params._buffer[k].value;
  out.shape_names = Names(i.shape_names);
  out.velocity_names = Names(i.velocity_names);
  out.actuated = i.actuated;
  out.torque_limit = i.torque_limit;
  out.command_timeout = i.command_timeout;
  out.spawned_at = i.spawned_at;
  return out;
}

Event FromWire(const sleigh_Event& e) {
  Event out;
  out.server = e.server;
  out.seq = e.seq;
  out.sim_time = e.sim_time;
  out.wall_time = e.wall_time;
  out.severity = static_cast<Severity>(e.severity);
  out.kind = static_cast<EventKind>(e.kind);
  out.code = static_cast<ErrorCode>(e.code);
  out.id = e.id;
  out.text = e.text;
  return out;
}

Clock FromWire(const sleigh_Clock& c) {
  Clock out;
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

ControllerReport FromWire(const sleigh_ControllerStatus& c) {
  ControllerReport out;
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
  for (uint32_t k = 0; k < c.plan._length; ++k) s.plan.emplace_back(c.plan._buffer[k].name, c.plan._buffer[k].value);
  s.measured_speed = c.measured_speed;
  s.speed_error = c.speed_error;
  s.heading_error = c.heading_error;
  s.cross_track = c.cross_track;
  s.mean_heading = c.mean_heading;
  return out;
}

ServerInfo FromWire(const sleigh_ServerInfo& s) {
  ServerInfo out;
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
  out.models = Names(s.models);
  out.time_mode = static_cast<TimeMode>(s.time_mode);
  out.controllers = s.controllers;
  return out;
}

}  // namespace sleigh::client::detail
