#include "sleigh/wire/topics.h"

namespace sleigh::wire {

const char* TopicName(Topic topic) {
  switch (topic) {
    case Topic::kState: return "sleigh/state";
    case Topic::kInstances: return "sleigh/instances";
    case Topic::kTorque: return "sleigh/torque";
    case Topic::kGoal: return "sleigh/goal";
    case Topic::kRequest: return "sleigh/request";
    case Topic::kReply: return "sleigh/reply";
    case Topic::kClock: return "sleigh/clock";
    case Topic::kController: return "sleigh/controller";
    case Topic::kEvents: return "sleigh/events";
    case Topic::kServers: return "sleigh/servers";
  }
  return "sleigh/unknown";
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
    dds_qset_liveliness(q, DDS_LIVELINESS_MANUAL_BY_PARTICIPANT, static_cast<dds_duration_t>(kCatalogueLease * 1e9));
  };
  switch (topic) {
    // Written by the simulation thread every tick (or every status_decimation ticks) for every
    // instance: best-effort, so that no reader (stopped, slow, far) can make a write block.
    case Topic::kState:
    case Topic::kClock:
    case Topic::kController:
      best_effort();
      keep_last(1);
      break;
    case Topic::kInstances:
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
    case Topic::kTorque:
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
    case Topic::kGoal:
      reliable();
      keep_last(1);
      break;
    case Topic::kRequest:
    case Topic::kReply:
      reliable();
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
      break;
    case Topic::kEvents:
      reliable();
      keep_last(kEventHistory);
      transient_local(kEventHistory);
      break;
    case Topic::kServers:
      reliable();
      keep_last(1);
      transient_local(1);
      if (writer) catalogue_lease();
      break;
  }
  return qos;
}

}  // namespace sleigh::wire
