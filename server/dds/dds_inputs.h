// sleighd's DDS inputs: one thread waits on the request, torque and goal readers (a waitset
// with read conditions and a guard condition for shutdown), translates every sample into a core
// command and posts it to the simulation thread. It never touches the world itself.
//
// Torque samples that are not data but an instance-state change (the writer's liveliness
// lapsed, or it was deleted: NOT_ALIVE_NO_WRITERS; or disposed) become TorqueWriterLost.
#pragma once

#include <dds/dds.h>

#include <functional>
#include <string>
#include <thread>

#include "core/commands.h"

namespace sleigh::server::dds {

class DdsInputs {
 public:
  using Post = std::function<void(Envelope)>;

  // Creates the readers; throws std::runtime_error on failure. Call Start to begin reading.
  DdsInputs(dds_entity_t participant, std::string server_name, Post post);
  ~DdsInputs();  // Stop()
  DdsInputs(const DdsInputs&) = delete;
  DdsInputs& operator=(const DdsInputs&) = delete;

  void Start();
  void Stop();  // wakes the thread and joins it; idempotent

 private:
  void Run();
  void TakeRequests();
  void TakeTorque();
  void TakeGoals();

  std::string server_;
  Post post_;
  dds_entity_t subscriber_ = 0;
  dds_entity_t request_ = 0, torque_ = 0, goal_ = 0;
  dds_entity_t waitset_ = 0, guard_ = 0;
  std::thread thread_;
};

}  // namespace sleigh::server::dds
