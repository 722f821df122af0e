// The owned C++ types of the wire contract: one struct per IDL type that leaves a server (the
// per-tick state, the catalogue, events, the clock, controller reports, server info). The server
// core fills them, the DDS adapters translate them (sleigh/wire/translate.h, one ToWire/FromWire
// pair per type), the client library hands them to its users (sleigh::client re-exports them).
// Plain data: no DDS here. Field meanings and units are those of idl/sleigh.idl.
//
// Each struct names its topic (kTopic) and lists its fields once more in VisitFields (name,
// member), in wire order, so that generic code (JSON and CSV printers, tests) iterates them
// instead of spelling them out again. `Streams` lists every type a client can subscribe to;
// `Record` the low-rate ones the server core publishes through one generic transport call. The
// recipe for a new topic: idl/README.md. Requests and replies: requests.h.
#pragma once

#include <cstdint>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include "sleigh/control/controller.h"
#include "sleigh/models/params.h"
#include "sleigh/protocol/codes.h"

namespace sleigh::protocol {

// One instance's state after a server tick (sleigh/state). The server publishes it from a
// zero-copy view of the integrator's state (server core's StateView); this is the owned form.
struct State {
  static constexpr const char* kTopic = "sleigh/state";
  std::string id;
  uint64_t seq = 0;       // server tick
  double t = 0.0;         // [s] simulated
  std::vector<double> x;  // [x, y, theta, shape..., velocities...] = the model's x = [q; v]
  size_t nq = 3;          // coordinates in x (pose + shape)
  double tau = 0.0;       // [N m] acting at t
  double lambda = 0.0;    // [N] constraint multiplier at t
  double energy = 0.0;    // [J] kinetic + potential
  ControlMode mode = ControlMode::kNone;
  InstanceStatus status = InstanceStatus::kRunning;

  template <class Self, class F>
  static void VisitFields(Self& s, F&& f) {
    f("id", s.id);
    f("seq", s.seq);
    f("t", s.t);
    f("x", s.x);
    f("nq", s.nq);
    f("tau", s.tau);
    f("lambda", s.lambda);
    f("energy", s.energy);
    f("mode", s.mode);
    f("status", s.status);
  }
};

// One entry of the fleet catalogue (sleigh/instances).
struct InstanceInfo {
  static constexpr const char* kTopic = "sleigh/instances";
  std::string id;
  std::string model;
  std::string server;  // the server that holds the instance
  ControlMode mode = ControlMode::kNone;
  InstanceStatus status = InstanceStatus::kRunning;
  std::string status_reason;                // CVODE's reason in FAULT
  models::ParamMap params;                  // current parameter values
  std::vector<std::string> shape_names;     // q[3..]
  std::vector<std::string> velocity_names;  // v
  bool actuated = false;
  double torque_limit = 0.0;     // [N m]
  double command_timeout = 0.0;  // [s], 0 = off
  double spawned_at = 0.0;       // [s] simulated
  control::Goal goal;            // the server-side goal (NoGoal: none); a viewer draws its path
  double spawned_utc = 0.0;      // [s] wall, UTC seconds since 1970: a spawn race keeps the older

  // x, y, theta, the shape names, the velocity names: the order of State::x, and the names
  // of `sleigh-analyze models`.
  std::vector<std::string> StateNames() const {
    std::vector<std::string> names{"x", "y", "theta"};
    names.insert(names.end(), shape_names.begin(), shape_names.end());
    names.insert(names.end(), velocity_names.begin(), velocity_names.end());
    return names;
  }

  template <class Self, class F>
  static void VisitFields(Self& s, F&& f) {
    f("id", s.id);
    f("model", s.model);
    f("server", s.server);
    f("mode", s.mode);
    f("status", s.status);
    f("status_reason", s.status_reason);
    f("params", s.params);
    f("shape_names", s.shape_names);
    f("velocity_names", s.velocity_names);
    f("actuated", s.actuated);
    f("torque_limit", s.torque_limit);
    f("command_timeout", s.command_timeout);
    f("spawned_at", s.spawned_at);
    f("goal", s.goal);
    f("spawned_utc", s.spawned_utc);
  }
};

// An error or a notable change (sleigh/events).
struct Event {
  static constexpr const char* kTopic = "sleigh/events";
  std::string server;
  uint64_t seq = 0;        // per server, from 1
  double sim_time = 0.0;   // [s]
  double wall_time = 0.0;  // [s] since the server started
  Severity severity = Severity::kInfo;
  EventKind kind = EventKind::kWorldChanged;
  ErrorCode code = ErrorCode::kOk;
  std::string id;  // the instance; empty for world events
  std::string text;

  template <class Self, class F>
  static void VisitFields(Self& s, F&& f) {
    f("server", s.server);
    f("seq", s.seq);
    f("sim_time", s.sim_time);
    f("wall_time", s.wall_time);
    f("severity", s.severity);
    f("kind", s.kind);
    f("code", s.code);
    f("id", s.id);
    f("text", s.text);
  }
};

// Simulated time of one server, every tick (sleigh/clock).
struct Clock {
  static constexpr const char* kTopic = "sleigh/clock";
  std::string server;
  uint64_t tick = 0;       // ticks executed since start
  double sim_time = 0.0;   // [s]
  double wall_time = 0.0;  // [s] since the server started (steady clock)
  double rate_hz = 0.0;    // [1/s] wall tick rate
  double rtf = 0.0;        // real-time factor: sim dt = rtf / rate_hz
  bool paused = false;
  bool as_fast_as_possible = false;
  uint64_t missed_ticks = 0;  // wall deadlines skipped because a tick overran
  double lateness = 0.0;      // [s] how late this tick started after its deadline

  template <class Self, class F>
  static void VisitFields(Self& s, F&& f) {
    f("server", s.server);
    f("tick", s.tick);
    f("sim_time", s.sim_time);
    f("wall_time", s.wall_time);
    f("rate_hz", s.rate_hz);
    f("rtf", s.rtf);
    f("paused", s.paused);
    f("as_fast_as_possible", s.as_fast_as_possible);
    f("missed_ticks", s.missed_ticks);
    f("lateness", s.lateness);
  }
};

// What a server-side controller computed, for one instance (sleigh/controller).
struct ControllerReport {
  static constexpr const char* kTopic = "sleigh/controller";
  std::string id;
  double t = 0.0;  // [s]
  control::ControllerStatus status;

  template <class Self, class F>
  static void VisitFields(Self& s, F&& f) {
    f("id", s.id);
    f("t", s.t);
    control::ControllerStatus::VisitFields(s.status, f);
  }
};

// Who serves and how loaded (sleigh/servers), about once a second per server.
struct ServerInfo {
  static constexpr const char* kTopic = "sleigh/servers";
  std::string name;
  std::string version;
  uint32_t instances = 0;
  uint32_t capacity = 0;
  double rate_hz = 0.0;
  double rtf = 0.0;
  bool paused = false;
  bool as_fast_as_possible = false;
  uint64_t ticks = 0;                        // executed
  uint64_t missed_ticks = 0;                 // skipped deadlines
  double lateness_p50 = 0.0;                 // [s] over the last lateness window
  double lateness_p99 = 0.0;                 // [s]
  double load = 0.0;                         // busy fraction of the tick period, last window
  std::vector<std::string> models;           // catalogue ids this server can spawn
  TimeMode time_mode = TimeMode::kRealtime;  // realtime, as fast as possible, lockstep, synchronous
  uint32_t controllers = 0;                  // registered lockstep controllers

  template <class Self, class F>
  static void VisitFields(Self& s, F&& f) {
    f("name", s.name);
    f("version", s.version);
    f("instances", s.instances);
    f("capacity", s.capacity);
    f("rate_hz", s.rate_hz);
    f("rtf", s.rtf);
    f("paused", s.paused);
    f("as_fast_as_possible", s.as_fast_as_possible);
    f("ticks", s.ticks);
    f("missed_ticks", s.missed_ticks);
    f("lateness_p50", s.lateness_p50);
    f("lateness_p99", s.lateness_p99);
    f("load", s.load);
    f("models", s.models);
    f("time_mode", s.time_mode);
    f("controllers", s.controllers);
  }
};

// Every type a client can subscribe to (sleigh::client::Client::Subscribe<T>, `sleighctl topic`).
using Streams = std::tuple<State, InstanceInfo, Event, Clock, ControllerReport, ServerInfo>;

// What the server core publishes through Transport::Publish: the low-rate types that are written
// as they come, in order, with no semantics of their own in the transport (the catalogue, events,
// the clock and states have calls of their own: registration, logging, the writer thread).
using Record = std::variant<ServerInfo>;

}  // namespace sleigh::protocol
