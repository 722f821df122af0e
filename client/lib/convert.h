// IDL samples -> client types. With client.cc the only client-library files that include the
// generated header.
#pragma once

#include "sleigh.h"
#include "sleigh/client/types.h"

namespace sleigh::client::detail {

State FromWire(const sleigh_State& s);
InstanceInfo FromWire(const sleigh_InstanceInfo& i);
Event FromWire(const sleigh_Event& e);
Clock FromWire(const sleigh_Clock& c);
ControllerReport FromWire(const sleigh_ControllerStatus& c);
ServerInfo FromWire(const sleigh_ServerInfo& s);

}  // namespace sleigh::client::detail
