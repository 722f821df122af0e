// The owned protocol types (sleigh/protocol/types.h, requests.h) <-> the idlc-generated C types:
// one ToWire/FromWire pair per type, shared by sleighd's and the client library's DDS adapters
// (goals and name-value lists: goal_wire.h). Only DDS adapter code includes this header.
//
// ToWire into a buffer: the sample's strings are copied into its bounded arrays, and its
// sequences point into the buffer's own storage, so fill the buffer with ToWire and write
// `buffer.sample` without copying or moving the buffer in between. Text longer than a bound is
// cut on a UTF-8 character boundary, lists longer than a bound are cut at the bound (clients
// check bounds before anything is sent: sleigh/client/client.h).
//
// FromWire throws std::invalid_argument for what this version cannot represent (an unknown
// request or goal kind, a name given twice in a list), naming the field.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sleigh.h"
#include "sleigh/control/controller.h"
#include "sleigh/protocol/requests.h"
#include "sleigh/protocol/types.h"
#include "sleigh/wire/goal_wire.h"

namespace sleigh::wire {

// Storage for a sequence of bounded IDL strings (char[N] each; std::array has the same layout).
using NameStorage = std::vector<std::array<char, sizeof(sleigh_BoundedName)>>;
using IdStorage = std::vector<std::array<char, sizeof(sleigh_InstanceId)>>;

// The sample of a protocol type and the storage its sequences point into, one specialization per
// type: ToWire(in, &buffer) fills buffer.sample. Generic code (the transport's records, the
// client's streams) writes and reads any type through it.
template <class T>
struct WireBuffer;

// sleigh/state (the server writes its zero-copy view with server/dds's own ToWire).
template <>
struct WireBuffer<protocol::State> {
  sleigh_State sample{};
  std::vector<double> shape, velocity;
};
void ToWire(const protocol::State& in, WireBuffer<protocol::State>* out);
protocol::State FromWire(const sleigh_State& in);

// sleigh/instances
template <>
struct WireBuffer<protocol::InstanceInfo> {
  sleigh_InstanceInfo sample{};
  std::vector<sleigh_NamedValue> params;
  NameStorage shape_names, velocity_names;
  WireGoal goal;
};
void ToWire(const protocol::InstanceInfo& in, WireBuffer<protocol::InstanceInfo>* out);
protocol::InstanceInfo FromWire(const sleigh_InstanceInfo& in);

// sleigh/events
template <>
struct WireBuffer<protocol::Event> {
  sleigh_Event sample{};
};
void ToWire(const protocol::Event& in, WireBuffer<protocol::Event>* out);
protocol::Event FromWire(const sleigh_Event& in);

// sleigh/clock
template <>
struct WireBuffer<protocol::Clock> {
  sleigh_Clock sample{};
};
void ToWire(const protocol::Clock& in, WireBuffer<protocol::Clock>* out);
protocol::Clock FromWire(const sleigh_Clock& in);

// sleigh/controller. The server writes (id, t, status) without building a report first.
template <>
struct WireBuffer<protocol::ControllerReport> {
  sleigh_ControllerStatus sample{};
  std::vector<sleigh_NamedValue> plan;
};
void ToWire(const std::string& id, double t, const control::ControllerStatus& in,
            WireBuffer<protocol::ControllerReport>* out);
inline void ToWire(const protocol::ControllerReport& in,
                   WireBuffer<protocol::ControllerReport>* out) {
  ToWire(in.id, in.t, in.status, out);
}
protocol::ControllerReport FromWire(const sleigh_ControllerStatus& in);

// sleigh/servers
template <>
struct WireBuffer<protocol::ServerInfo> {
  sleigh_ServerInfo sample{};
  NameStorage models;
};
void ToWire(const protocol::ServerInfo& in, WireBuffer<protocol::ServerInfo>* out);
protocol::ServerInfo FromWire(const sleigh_ServerInfo& in);

// sleigh/request: the body union (the caller sets Request.client, seq and server).
// Throws std::invalid_argument for a goal with more waypoints than the IDL bound.
struct RequestBuffer {
  sleigh_RequestBody body{};
  std::vector<sleigh_NamedValue> params, init;
  WireGoal goal;
};
void ToWire(const protocol::Request& in, RequestBuffer* out);
protocol::Request FromWire(const sleigh_RequestBody& in);

// sleigh/torque
sleigh_TorqueCommand ToWire(const protocol::TorqueSample& in);
protocol::TorqueSample FromWire(const sleigh_TorqueCommand& in);

// sleigh/goal
struct GoalBuffer {
  sleigh_Goal sample{};
  WireGoal goal;
};
void ToWire(const protocol::GoalRequest& in, GoalBuffer* out);
protocol::GoalRequest FromWire(const sleigh_Goal& in);

// sleigh/reply (the caller sets Reply.client and seq: the addressing of the request).
struct ReplyBuffer {
  sleigh_Reply sample{};
  IdStorage ids;
};
void ToWire(const protocol::Reply& in, ReplyBuffer* out);
protocol::Reply FromWire(const sleigh_Reply& in);

}  // namespace sleigh::wire
