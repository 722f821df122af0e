// The wire's samples as core commands, and the core's zero-copy state view as a sample. Every
// other type pair is translated by sleigh::wire (sleigh/wire/translate.h), shared with the client
// library. With dds_transport.cc and dds_inputs.cc the only server files that include the
// generated header.
#pragma once

#include "sleigh.h"
#include "sleigh/server/commands.h"
#include "sleigh/server/types.h"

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

// The sample points into `in.x`.
sleigh_State ToWire(const StateView& in);

}  // namespace sleigh::server::dds
