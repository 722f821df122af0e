// The topics: names, the IDL type each carries, and the one function that defines every topic's
// QoS, shared by sleighd and the client library so both sides always agree. A topic has a row
// in kTopics (name, QoS profile) and, when it carries a published protocol type, a TopicOf<T>
// specialization; a new topic reuses the profile of a topic like it (recipe: idl/README.md).
//
//  topic              profile       reliability  durability       history       notes
//  sleigh/state       kStream       best-effort  volatile         keep-last 1   the sim thread
//  never blocks on a reader sleigh/controller  kStream       best-effort  volatile keep-last 1 like
//  state sleigh/clock       kStream       best-effort  volatile         keep-last 1
//  sleigh/instances   kCatalogue    reliable     transient-local  keep-last 1   kill = dispose;
//  durability service depth 1;
//                                                                               writers:
//                                                                               MANUAL_BY_PARTICIPANT
//                                                                               lease
//                                                                               kCatalogueLease,
//                                                                               autodispose off
//  sleigh/servers     kAnnouncement reliable     transient-local  keep-last 1   writers:
//  MANUAL_BY_PARTICIPANT lease kCatalogueLease sleigh/events      kLog          reliable
//  transient-local  keep-last 64  durability service depth 64 (guide §3.1) sleigh/torque kTorque
//  reliable     volatile         keep-last 1   writers: MANUAL_BY_TOPIC lease, autodispose off
//  sleigh/goal        kCommand      reliable     volatile         keep-last 1
//  sleigh/request     kRequest      reliable     volatile         keep-all      keyed by client
//  GUID (guide §5); requests on instances sleigh/admin       kRequest      reliable     volatile
//  keep-all      spawn, kill and world control (RequestTopic) sleigh/reply       kRequest reliable
//  volatile         keep-all      the replies to both
//
// No DEADLINE QoS anywhere: Cyclone 0.10.2 loses track of a writer once a reader deadline is
// missed (guide §3.4); the server tracks "last command" itself (command timeout).
#pragma once

#include <dds/dds.h>

#include <memory>

#include "sleigh.h"
#include "sleigh/protocol/types.h"

namespace sleigh::wire {

enum class Topic {
  kState,
  kInstances,
  kTorque,
  kGoal,
  kRequest,
  kReply,
  kClock,
  kController,
  kEvents,
  kServers,
  kAdmin
};
enum class Endpoint { kTopic, kReader, kWriter };

// The QoS shapes of the table above.
enum class Profile { kStream, kCatalogue, kAnnouncement, kLog, kTorque, kCommand, kRequest };

struct TopicSpec {
  Topic topic;
  const char* name;
  Profile profile;
};
// In the order of Topic.
inline constexpr TopicSpec kTopics[] = {
    {Topic::kState, protocol::State::kTopic, Profile::kStream},
    {Topic::kInstances, protocol::InstanceInfo::kTopic, Profile::kCatalogue},
    {Topic::kTorque, "sleigh/torque", Profile::kTorque},
    {Topic::kGoal, "sleigh/goal", Profile::kCommand},
    {Topic::kRequest, "sleigh/request", Profile::kRequest},
    {Topic::kReply, "sleigh/reply", Profile::kRequest},
    {Topic::kClock, protocol::Clock::kTopic, Profile::kStream},
    {Topic::kController, protocol::ControllerReport::kTopic, Profile::kStream},
    {Topic::kEvents, protocol::Event::kTopic, Profile::kLog},
    {Topic::kServers, protocol::ServerInfo::kTopic, Profile::kAnnouncement},
    {Topic::kAdmin, "sleigh/admin", Profile::kRequest},
};
inline constexpr int kTopicCount = sizeof(kTopics) / sizeof(kTopics[0]);

// "sleigh/state", ...
inline const char* TopicName(Topic topic) { return kTopics[static_cast<int>(topic)].name; }

// The topic a request goes on. Requests that change the fleet or the world's time (spawn, kill,
// pause, resume, step, rate) go on sleigh/admin, all others (requests on one instance, list) on
// sleigh/request, so that DDS Security's access control draws the line between the operator and
// the admin role (security/README.md): an identity without publish permission on sleigh/admin
// cannot even create the writer, and no server reader matches a writer its permissions lack. The
// server answers an op on the wrong topic with BAD_REQUEST; LIST is taken on both (it is the
// client's handshake with a server on each topic).
Topic RequestTopic(protocol::Op op);

// The topic of a published protocol type and its IDL type.
template <class T>
struct TopicOf;
template <>
struct TopicOf<protocol::State> {
  static constexpr Topic kTopic = Topic::kState;
  static const dds_topic_descriptor_t* Descriptor() { return &sleigh_State_desc; }
};
template <>
struct TopicOf<protocol::InstanceInfo> {
  static constexpr Topic kTopic = Topic::kInstances;
  static const dds_topic_descriptor_t* Descriptor() { return &sleigh_InstanceInfo_desc; }
};
template <>
struct TopicOf<protocol::Event> {
  static constexpr Topic kTopic = Topic::kEvents;
  static const dds_topic_descriptor_t* Descriptor() { return &sleigh_Event_desc; }
};
template <>
struct TopicOf<protocol::Clock> {
  static constexpr Topic kTopic = Topic::kClock;
  static const dds_topic_descriptor_t* Descriptor() { return &sleigh_Clock_desc; }
};
template <>
struct TopicOf<protocol::ControllerReport> {
  static constexpr Topic kTopic = Topic::kController;
  static const dds_topic_descriptor_t* Descriptor() { return &sleigh_ControllerStatus_desc; }
};
template <>
struct TopicOf<protocol::ServerInfo> {
  static constexpr Topic kTopic = Topic::kServers;
  static const dds_topic_descriptor_t* Descriptor() { return &sleigh_ServerInfo_desc; }
};

// Depth of the events history kept for late joiners.
inline constexpr int kEventHistory = 64;

// Writer liveliness lease of torque writers unless the client chooses another one [s].
inline constexpr double kDefaultTorqueLease = 0.5;

// Writer liveliness lease of a server's catalogue entries and ServerInfo [s]. A server that dies
// without a goodbye (kill -9, a lost host) has its instances and its ServerInfo turn
// NOT_ALIVE_NO_WRITERS in every reader one lease after its last liveliness assertion, instead
// of after the participant lease (10 s). MANUAL_BY_PARTICIPANT: the server's process asserts its
// participant every kCatalogueAssertPeriod from a thread of its own (AUTOMATIC liveliness,
// asserted by Cyclone itself at a good part of the lease, lapsed now and then on this loaded
// 2-core machine: a starved reader expires the lease before it processes the renewal).
inline constexpr double kCatalogueLease = 2.0;
inline constexpr double kCatalogueAssertPeriod = 0.1;

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// The QoS of `topic` for a topic, reader or writer entity. Torque writers get liveliness
// MANUAL_BY_TOPIC with `torque_lease` seconds (ignored for every other endpoint).
QosPtr MakeQos(Topic topic, Endpoint endpoint, double torque_lease = kDefaultTorqueLease);

// The topic entity of `topic` on `participant`, with its QoS; throws std::runtime_error naming the
// topic when DDS refuses.
dds_entity_t MakeTopic(dds_entity_t participant, Topic topic,
                       const dds_topic_descriptor_t* descriptor);

}  // namespace sleigh::wire
