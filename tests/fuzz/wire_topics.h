// The topics whose samples a sleigh program takes from the network, in the order the wire
// fuzz target's first input byte selects them (byte % kTopicCount). Shared by the target and
// the seed writer, so a seed file's first byte names the topic its CDR bytes belong to.
#pragma once

#include "sleigh.h"

namespace sleigh::fuzz {

struct WireTopic {
  const char* name;  // the corpus file prefix
  const dds_topic_descriptor_t* desc;
};

inline const WireTopic kWireTopics[] = {
    // Read by sleighd.
    {"request", &sleigh_Request_desc},
    {"torque", &sleigh_TorqueCommand_desc},
    {"goal", &sleigh_Goal_desc},
    {"instances", &sleigh_InstanceInfo_desc},  // also by the client library
    // Read by the client library.
    {"reply", &sleigh_Reply_desc},
    {"state", &sleigh_State_desc},
    {"events", &sleigh_Event_desc},
    {"clock", &sleigh_Clock_desc},
    {"controller", &sleigh_ControllerStatus_desc},
    {"servers", &sleigh_ServerInfo_desc},
};
inline constexpr int kTopicCount = sizeof(kWireTopics) / sizeof(kWireTopics[0]);

}  // namespace sleigh::fuzz
