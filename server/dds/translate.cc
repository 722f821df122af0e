#include "translate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sleigh/wire/goal_wire.h"

namespace sleigh::server::dds {
namespace {

using wire::CopyBounded;

// The core's codes are the IDL's enumerators (idl/sleigh.idl says so; checked here).
static_assert(static_cast<int>(ErrorCode::kInternal) == sleigh_ERR_INTERNAL);
static_assert(static_cast<int>(ErrorCode::kCapacity) == sleigh_ERR_CAPACITY);
static_assert(static_cast<int>(ErrorCode::kTorqueLimit) == sleigh_ERR_TORQUE_LIMIT);
static_assert(static_cast<int>(ControlMode::kWell) == sleigh_MODE_WELL);
static_assert(static_cast<int>(ControlMode::kExternal) == sleigh_MODE_EXTERNAL);
static_assert(static_cast<int>(InstanceStatus::kFault) == sleigh_STATUS_FAULT);
static_assert(static_cast<int>(EventKind::kWorldChanged) == sleigh_EV_WORLD_CHANGED);
static_assert(static_cast<int>(EventKind::kTorqueSaturated) == sleigh_EV_TORQUE_SATURATED);
static_assert(static_cast<int>(EventKind::kTorqueWriterLost) == sleigh_EV_TORQUE_WRITER_LOST);
static_assert(static_cast<int>(Severity::kError) == sleigh_SEV_ERROR);
static_assert(static_cast<int>(TimeMode::kAsFastAsPossible) == sleigh_TIME_AS_FAST_AS_POSSIBLE);
static_assert(static_cast<int>(TimeMode::kSynchronous) == sleigh_TIME_SYNCHRONOUS);
static_assert(static_cast<int>(EventKind::kControllerDropped) == sleigh_EV_CONTROLLER_DROPPED);

std::optional<double> Optional(double v) { return std::isnan(v) ? std::nullopt : std::optional<double>(v); }

constexpr size_t kMaxNamedValues = 32;  // NamedValues bound

// A bounded sequence of bounded names pointing into `storage` (at most `bound` entries).
dds_sequence_sleigh_BoundedName Names(const std::vector<std::string>& from, size_t bound, NameStorage* storage) {
  storage->resize(std::min(from.size(), bound));
  for (size_t k = 0; k < storage->size(); ++k) CopyBounded((*storage)[k].data(), (*storage)[k].size(), from[k]);
  const auto n = static_cast<uint32_t>(storage->size());
  return {n, n, reinterpret_cast<sleigh_BoundedName*>(storage->data()), false};
}

Command Translate(const sleigh_RequestBody& body) {
  switch (body._d) {
    case sleigh_OP_SPAWN: {
      const auto& a = body._u.spawn;
      InstanceSpec spec;
      spec.id = a.id;
      spec.model = a.model;
      spec.params = wire::FromWire(a.params, "params");
      spec.init = wire::FromWire(a.init, "init");
      spec.torque_limit = Optional(a.torque_limit);
      spec.command_timeout = Optional(a.command_timeout);
      spec.rtol = Optional(a.rtol);
      spec.atol = Optional(a.atol);
      spec.goal = wire::FromWire(a.goal);
      return SpawnCommand{spec};
    }
    case sleigh_OP_KILL: return KillCommand{body._u.kill};
    case sleigh_OP_RESET: return ResetCommand{body._u.reset.id, wire::FromWire(body._u.reset.init, "init")};
    case sleigh_OP_SET_PARAMS:
      return SetParamsCommand{body._u.set_params.id, wire::FromWire(body._u.set_params.params, "params")};
    case sleigh_OP_PAUSE: return PauseCommand{};
    case sleigh_OP_RESUME: return ResumeCommand{};
    case sleigh_OP_STEP: return StepCommand{body._u.step};
    case sleigh_OP_SET_RATE:
      if (body._u.rate.mode > sleigh_TIME_SYNCHRONOUS)
        throw std::invalid_argument("rate: unknown time mode " + std::to_string(body._u.rate.mode));
      return SetRateCommand{body._u.rate.rate_hz, body._u.rate.rtf, static_cast<TimeMode>(body._u.rate.mode)};
    case sleigh_OP_LIST: return ListCommand{};
    case sleigh_OP_TORQUE: return TorqueCommand{body._u.torque.id, body._u.torque.tau, TorqueSource::kRequest};
    case sleigh_OP_SET_GOAL: return GoalCommand{body._u.goal.id, wire::FromWire(body._u.goal.goal)};
    case sleigh_OP_REGISTER_CONTROLLER: return RegisterControllerCommand{body._u.register_controller};
    case sleigh_OP_UNREGISTER_CONTROLLER: return UnregisterControllerCommand{body._u.unregister_controller};
  }
  throw std::invalid_argument("unknown op " + std::to_string(body._d));
}

}  // namespace

RequestOrigin OriginOf(const sleigh_Request& request) {
  RequestOrigin origin;
  std::copy(std::begin(request.client), std::end(request.client), origin.client.begin());
  origin.seq = request.seq;
  origin.op = request.body._d;
  return origin;
}

Envelope FromWire(const sleigh_Request& request) {
  const RequestOrigin origin = OriginOf(request);
  try {
    return {Translate(request.body), origin};
  } catch (const std::invalid_argument& e) {
    return {InvalidCommand{ErrorCode::kBadRequest, e.what()}, origin};
  } catch (const std::exception& e) {
    return {InvalidCommand{ErrorCode::kInternal, std::string("request could not be translated: ") + e.what()}, origin};
  }
}

Envelope FromWire(const sleigh_TorqueCommand& torque) {
  return {TorqueCommand{torque.id, torque.tau, TorqueSource::kTopic, torque.answers}, std::nullopt};
}

Envelope FromWire(const sleigh_Goal& goal) {
  try {
    return {GoalCommand{goal.id, wire::FromWire(goal.spec)}, std::nullopt};
  } catch (const std::invalid_argument& e) {
    return {InvalidCommand{ErrorCode::kBadRequest, e.what()}, std::nullopt};
  } catch (const std::exception& e) {
    return {InvalidCommand{ErrorCode::kInternal, std::string("goal could not be translated: ") + e.what()}, std::nullopt};
  }
}

void ToWire(const InstanceSnapshot& in, const std::string& server, InstanceInfoBuffer* out) {
  sleigh_InstanceInfo& i = out->info;
  i = sleigh_InstanceInfo{};
  CopyBounded(i.id, in.id);
  CopyBounded(i.model, in.model);
  CopyBounded(i.server, server);
  i.mode = static_cast<sleigh_ControlMode>(in.mode);
  i.status = static_cast<sleigh_InstanceStatus>(in.status);
  CopyBounded(i.status_reason, in.status_reason);
  out->params = wire::ToWire(in.params);
  out->params.resize(std::min(out->params.size(), kMaxNamedValues));
  i.params = wire::View(out->params);
  i.shape_names = Names(in.shape_names, 16, &out->shape_names);
  i.velocity_names = Names(in.velocity_names, 16, &out->velocity_names);
  i.actuated = in.actuated;
  i.torque_limit = in.torque_limit;
  i.command_timeout = in.command_timeout;
  i.spawned_at = in.spawned_at;
}

sleigh_State ToWire(const StateView& in) {
  sleigh_State s{};
  CopyBounded(s.id, *in.id);
  s.seq = in.seq;
  s.t = in.t;
  s.x = in.x[0];
  s.y = in.x[1];
  s.theta = in.x[2];
  const auto shape = static_cast<uint32_t>(std::min(in.nq - 3, 16));
  const auto velocity = static_cast<uint32_t>(std::min(in.nv, 16));
  s.shape = {shape, shape, const_cast<double*>(in.x + 3), false};
  s.velocity = {velocity, velocity, const_cast<double*>(in.x + in.nq), false};
  s.tau = in.tau;
  s.lambda = in.lambda;
  s.energy = in.energy;
  s.mode = static_cast<sleigh_ControlMode>(in.mode);
  s.status = static_cast<sleigh_InstanceStatus>(in.status);
  return s;
}

void ToWire(const std::string& id, double t, const control::ControllerStatus& in, ControllerStatusBuffer* out) {
  sleigh_ControllerStatus& s = out->status;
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
    if (out->plan.size() == kMaxNamedValues) break;
    sleigh_NamedValue v{};
    CopyBounded(v.name, name);
    v.value = value;
    out->plan.push_back(v);
  }
  s.plan = wire::View(out->plan);
  s.measured_speed = in.measured_speed;
  s.speed_error = in.speed_error;
  s.heading_error = in.heading_error;
  s.cross_track = in.cross_track;
  s.mean_heading = in.mean_heading;
}

sleigh_Clock ToWire(const ClockSample& in, const std::string& server) {
  sleigh_Clock c{};
  CopyBounded(c.server, server);
  c.tick = in.tick;
  c.sim_time = in.sim_time;
  c.wall_time = in.wall_time;
  c.rate_hz = in.rate_hz;
  c.rtf = in.rtf;
  c.paused = in.paused;
  c.as_fast_as_possible = in.as_fast_as_possible;
  c.missed_ticks = in.missed_ticks;
  c.lateness = in.lateness;
  return c;
}

sleigh_Event ToWire(const EventRecord& in, const std::string& server) {
  sleigh_Event e{};
  CopyBounded(e.server, server);
  e.seq = in.seq;
  e.sim_time = in.sim_time;
  e.wall_time = in.wall_time;
  e.severity = static_cast<sleigh_Severity>(in.severity);
  e.kind = static_cast<sleigh_EventKind>(in.kind);
  e.code = static_cast<sleigh_ErrorCode>(in.code);
  CopyBounded(e.id, in.id);
  CopyBounded(e.text, in.text);
  return e;
}

void ToWire(const ServerSnapshot& in, ServerInfoBuffer* out) {
  sleigh_ServerInfo& s = out->info;
  s = sleigh_ServerInfo{};
  CopyBounded(s.name, in.name);
  CopyBounded(s.version, SLEIGH_VERSION);
  s.instances = static_cast<uint32_t>(in.instances);
  s.capacity = static_cast<uint32_t>(in.capacity);
  s.rate_hz = in.rate_hz;
  s.rtf = in.rtf;
  s.paused = in.paused;
  s.as_fast_as_possible = in.as_fast_as_possible;
  s.ticks = in.ticks;
  s.missed_ticks = in.missed_ticks;
  s.lateness_p50 = in.lateness_p50;
  s.lateness_p99 = in.lateness_p99;
  s.load = in.load;
  s.models = Names(in.models, 64, &out->models);
  s.time_mode = static_cast<sleigh_TimeMode>(in.time_mode);
  s.controllers = static_cast<uint32_t>(in.controllers);
}

void ToWire(const RequestOrigin& origin, const ReplyData& in, const std::string& server, ReplyBuffer* out) {
  sleigh_Reply& r = out->reply;
  r = sleigh_Reply{};
  std::copy(origin.client.begin(), origin.client.end(), std::begin(r.client));
  r.seq = origin.seq;
  CopyBounded(r.server, server);
  r.op = static_cast<sleigh_Op>(origin.op);
  r.code = static_cast<sleigh_ErrorCode>(in.result.code);
  CopyBounded(r.message, in.result.message);
  CopyBounded(r.id, in.id);
  out->ids.resize(in.ids.size());
  for (size_t k = 0; k < in.ids.size(); ++k) CopyBounded(out->ids[k].data(), out->ids[k].size(), in.ids[k]);
  const auto n = static_cast<uint32_t>(out->ids.size());
  r.ids = {n, n, reinterpret_cast<sleigh_InstanceId*>(out->ids.data()), false};
  r.tick = in.tick;
  r.sim_time = in.sim_time;
}

}  // namespace sleigh::server::dds
