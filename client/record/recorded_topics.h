// The DDS topics sleigh-record can record and sleigh-replay republish: each wire::Topic with its
// short name and its idlc-generated type. DDS adapter code of client/record only.
#pragma once

#include <dds/dds.h>

#include <string>
#include <vector>

#include "sleigh/wire/topics.h"

namespace sleigh::record {

struct RecordedTopic {
  wire::Topic topic;
  std::string name;        // "sleigh/state"
  std::string short_name;  // "state"
  const dds_topic_descriptor_t* descriptor;
};

// Every topic of wire::kTopics, in its order.
const std::vector<RecordedTopic>& RecordedTopics();
// By short name; nullptr when there is none.
const RecordedTopic* FindTopic(const std::string& short_name);

}  // namespace sleigh::record
