#include "recorded_topics.h"

#include "sleigh.h"

namespace sleigh::record {
namespace {

const dds_topic_descriptor_t* DescriptorOf(wire::Topic t) {
  switch (t) {  // exhaustive: a new topic fails to compile here (-Wswitch) until it is listed
    case wire::Topic::kState:
      return &sleigh_State_desc;
    case wire::Topic::kInstances:
      return &sleigh_InstanceInfo_desc;
    case wire::Topic::kTorque:
      return &sleigh_TorqueCommand_desc;
    case wire::Topic::kGoal:
      return &sleigh_Goal_desc;
    case wire::Topic::kRequest:
      return &sleigh_Request_desc;
    case wire::Topic::kReply:
      return &sleigh_Reply_desc;
    case wire::Topic::kClock:
      return &sleigh_Clock_desc;
    case wire::Topic::kController:
      return &sleigh_ControllerStatus_desc;
    case wire::Topic::kEvents:
      return &sleigh_Event_desc;
    case wire::Topic::kServers:
      return &sleigh_ServerInfo_desc;
  }
  return nullptr;
}

std::vector<RecordedTopic> MakeTopics() {
  std::vector<RecordedTopic> out;
  for (const wire::TopicSpec& spec : wire::kTopics) {
    const std::string name = spec.name;
    out.push_back({spec.topic, name, name.substr(name.find('/') + 1), DescriptorOf(spec.topic)});
  }
  return out;
}

}  // namespace

const std::vector<RecordedTopic>& RecordedTopics() {
  static const std::vector<RecordedTopic> topics = MakeTopics();
  return topics;
}

const RecordedTopic* FindTopic(const std::string& short_name) {
  for (const RecordedTopic& t : RecordedTopics())
    if (t.short_name == short_name) return &t;
  return nullptr;
}

}  // namespace sleigh::record
