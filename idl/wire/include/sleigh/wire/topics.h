// Topic names and the one function that defines every topic's QoS, shared by sleighd and the
// client library so both sides always agree. Cyclone DDS C API only; no generated types here.
//
//  topic              reliability  durability       history        notes
//  sleigh/state       best-effort  volatile         keep-last 1    the sim thread never blocks on a reader
//  sleigh/instances   reliable     transient-local  keep-last 1    kill = dispose; durability service depth 1;
//                                                                  writers: MANUAL_BY_PARTICIPANT lease kCatalogueLease, autodispose off
//  sleigh/torque      reliable     volatile         keep-last 1    writers: MANUAL_BY_TOPIC lease, autodispose off
//  sleigh/goal        reliable     volatile         keep-last 1
//  sleigh/request     reliable     volatile         keep-all       keyed by client GUID (guide §5)
//  sleigh/reply       reliable     volatile         keep-all
//  sleigh/clock       best-effort  volatile         keep-last 1
//  sleigh/controller  best-effort  volatile         keep-last 1    like state: the sim thread never blocks
//  sleigh/events      reliable     transient-local  keep-last 64   durability service depth 64 (guide §3.1)
//  sleigh/servers     reliable     transient-local  keep-last 1    writers: MANUAL_BY_PARTICIPANT lease kCatalogueLease
//
// No DEADLINE QoS anywhere: Cyclone 0.10.2 loses track of a writer once a reader deadline is
// missed (guide §3.4); the server tracks "last command" itself (command timeout).
#pragma once

#include <dds/dds.h>

#include <memory>

namespace sleigh::wire {

enum class Topic { kState, kInstances, kTorque, kGoal, kRequest, kReply, kClock, kController, kEvents, kServers };
enum class Endpoint { kTopic, kReader, kWriter };

// "sleigh/state", ...
const char* TopicName(Topic topic);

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

}  // namespace sleigh::wire
