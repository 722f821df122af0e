#include "sleigh/wire/topics.h"

#include <stdexcept>
#include <string>

namespace sleigh::wire {

namespace {

constexpr bool InTopicOrder() {
  for (int i = 0; i < kTopicCount; ++i)
    if (static_cast<int>(kTopics[i].topic) != i) return false;
  return true;
}
static_assert(InTopicOrder(), "kTopics lists the topics in the order of Topic");

}  // namespace

Topic RequestTopic(protocol::Op op) {
  switch (op) {
    case protocol::Op::kSpawn:
    case protocol::Op::kKill:
    case protocol::Op::kPause:
    case protocol::Op::kResume:
    case protocol::Op::kStep:
    case protocol::Op::kSetRate:
      return Topic::kAdmin;
    case protocol::Op::kNone:  // refused on either (no body)
    case protocol::Op::kReset:
    case protocol::Op::kSetParams:
    case protocol::Op::kList:
    case protocol::Op::kTorque:
    case protocol::Op::kSetGoal:
    case protocol::Op::kRegisterController:
    case protocol::Op::kUnregisterController:
      return Topic::kRequest;
  }
  return Topic::kRequest;
}

dds_entity_t MakeTopic(dds_entity_t participant, Topic t,
                       const dds_topic_descriptor_t* descriptor) {
  auto qos = MakeQos(t, Endpoint::kTopic);
  const dds_entity_t topic =
      dds_create_topic(participant, descriptor, TopicName(t), qos.get(), nullptr);
  if (topic < 0)
    throw std::runtime_error(std::string("cannot create topic ") + TopicName(t) + ": " +
                             dds_strretcode(topic));
  return topic;
}

QosPtr MakeQos(Topic topic, Endpoint endpoint, double torque_lease) {
  QosPtr qos(dds_create_qos());
  dds_qos_t* q = qos.get();
  const bool writer = endpoint == Endpoint::kWriter;
  // A reliable writer blocks at most this long when a reader's queue is full, then drops;
  // small so that a stuck client cannot stall the simulation thread for long.
  const dds_duration_t kMaxBlocking = DDS_MSECS(50);
  auto reliable = [&] { dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, kMaxBlocking); };
  auto best_effort = [&] { dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0); };
  auto keep_last = [&](int depth) { dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth); };
  // Transient-local late joiners get what the durability service keeps, not the writer's
  // history (guide §3.1): set both to the same depth.
  auto transient_local = [&](int depth) {
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    if (writer)
      dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  };
  auto catalogue_lease = [&] {
    dds_qset_liveliness(q, DDS_LIVELINESS_MANUAL_BY_PARTICIPANT,
                        static_cast<dds_duration_t>(kCatalogueLease * 1e9));
  };
  switch (kTopics[static_cast<int>(topic)].profile) {
    // Written by the simulation thread every tick (or every status_decimation ticks) for every
    // instance: best-effort, so that no reader (stopped, slow, far) can make a write block.
    case Profile::kStream:
      best_effort();
      keep_last(1);
      break;
    case Profile::kCatalogue:
      reliable();
      keep_last(1);
      transient_local(1);
      if (writer) {
        // kill = an explicit dispose. Autodispose off: a server giving up an id that another
        // server also holds (a spawn race, world.h) unregisters it without deleting the other
        // server's entry. A server that stops or dies still takes its fleet along: its entries
        // turn NOT_ALIVE_NO_WRITERS (writer deleted, or its lease lapsed).
        dds_qset_writer_data_lifecycle(q, false);
        catalogue_lease();
      }
      break;
    case Profile::kAnnouncement:
      reliable();
      keep_last(1);
      transient_local(1);
      if (writer) catalogue_lease();
      break;
    case Profile::kLog:
      reliable();
      keep_last(kEventHistory);
      transient_local(kEventHistory);
      break;
    case Profile::kTorque:
      reliable();
      keep_last(1);
      if (writer) {
        // Every write asserts liveliness; a writer silent for a lease is "not alive" and the
        // server zeroes its torque. Autodispose off so that a lost writer shows as
        // NOT_ALIVE_NO_WRITERS, not as a deliberate dispose (guide §3.3).
        dds_qset_liveliness(q, DDS_LIVELINESS_MANUAL_BY_TOPIC,
                            static_cast<dds_duration_t>(torque_lease * 1e9));
        dds_qset_writer_data_lifecycle(q, false);
      }
      break;
    case Profile::kCommand:
      reliable();
      keep_last(1);
      break;
    case Profile::kRequest:
      reliable();
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
      break;
  }
  return qos;
}

}  // namespace sleigh::wire
