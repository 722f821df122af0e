// What the client reads and writes as streams rather than requests: a Stream over one reader
// of any protocol::Streams topic, the torque writers, and the sleigh/goal writer. Private to
// libsleigh_client.
#pragma once

#include <dds/dds.h>

#include <memory>
#include <mutex>
#include <string>

#include "session.h"
#include "sleigh/client/client.h"

namespace sleigh::client {

class Streams {
 public:
  explicit Streams(Session& session) : session_(session) {}

  // Every data sample of T's topic, keeping `depth` samples per instance (<= 1: the topic's own
  // history); with `id`, for State and ControllerReport (keyed by instance), of that instance
  // only. Defined, and emitted, in streams.cc for every type of protocol::Streams.
  template <class T>
  std::unique_ptr<Stream<T>> Subscribe(int depth, const std::string& id = "");

  // A torque writer for `id` with a liveliness lease of `lease_s` seconds (checked by the
  // caller), once the server's torque reader has matched it; throws RequestError(kTimeout) when
  // none has within ClientOptions::timeout.
  std::unique_ptr<TorqueWriter> MakeTorqueWriter(const std::string& id, double lease_s);

  // Writes `goal` on sleigh/goal. The first call makes the writer and waits (within
  // ClientOptions::timeout) for a server's goal reader: the topic is volatile, a goal written
  // before that is lost. Throws RequestError(kInvalidGoal) for a goal the wire cannot carry.
  void SendGoal(const protocol::GoalRequest& goal);

 private:
  Session& session_;
  std::mutex goal_mu_;
  dds_entity_t goal_writer_ = 0;  // made on the first SendGoal (goal_mu_)
};

}  // namespace sleigh::client
