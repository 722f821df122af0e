// IDL <-> server core types. With dds_transport.cc and dds_inputs.cc the only server files that
// include the generated header.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/commands.h"
#include "core/types.h"
#include "sleigh.h"

namespace sleigh::server::dds {

// A request as a core command with its origin. Malformed requests (unknown op, a name given
// twice) become an InvalidCommand, so the core replies with BAD_REQUEST and logs an event; any
// other failure to translate one becomes an INTERNAL InvalidCommand (never an exception).
Envelope FromWire(const sleigh_Request& request);
// Where the reply to `request` goes.
RequestOrigin OriginOf(const sleigh_Request& request);
// A sample of sleigh/torque or sleigh/goal.
Envelope FromWire(const sleigh_TorqueCommand& torque);
Envelope FromWire(const sleigh_Goal& goal);

// Storage for a sequence of bounded IDL strings (char[N] each; std::array has the same layout).
using NameStorage = std::vector<std::array<char, sizeof(sleigh_BoundedName)>>;
using IdStorage = std::vector<std::array<char, sizeof(sleigh_InstanceId)>>;

// Storage that the IDL samples below point into; reused between calls.
struct InstanceInfoBuffer {
  sleigh_InstanceInfo info{};
  std::vector<sleigh_NamedValue> params;
  NameStorage shape_names;
  NameStorage velocity_names;
};
void ToWire(const InstanceSnapshot& in, const std::string& server, InstanceInfoBuffer* out);

// The sample points into `in.x`.
sleigh_State ToWire(const StateView& in);

struct ControllerStatusBuffer {
  sleigh_ControllerStatus status{};
  std::vector<sleigh_NamedValue> plan;
};
void ToWire(const std::string& id, double t, const control::ControllerStatus& in, ControllerStatusBuffer* out);

sleigh_Clock ToWire(const ClockSample& in, const std::string& server);
sleigh_Event ToWire(const EventRecord& in, const std::string& server);

struct ServerInfoBuffer {
  sleigh_ServerInfo info{};
  NameStorage models;
};
void ToWire(const ServerSnapshot& in, ServerInfoBuffer* out);

struct ReplyBuffer {
  sleigh_Reply reply{};
  IdStorage ids;
};
void ToWire(const RequestOrigin& origin, const ReplyData& in, const std::string& server, ReplyBuffer* out);

}  // namespace sleigh::server::dds
