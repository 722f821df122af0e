// World::Capture and World::Restore (world.h, checkpoint.h).
#include <cmath>
#include <set>
#include <string>

#include "sleigh/server/world.h"

namespace sleigh::server {

FleetCheckpoint World::Capture() const {
  FleetCheckpoint c;
  c.server = config_.name;
  c.tick = tick_;
  c.sim_time = sim_time_;
  c.instances.reserve(fleet_.size());
  for (const auto& instance : fleet_.instances()) c.instances.push_back(instance->Record());
  return c;
}

void World::Restore(const FleetCheckpoint& checkpoint, double wall_now) {
  if (fleet_.size() != 0 || plans_.pending() != 0)
    throw CheckpointError("restore: the fleet is not empty");
  if (static_cast<int>(checkpoint.instances.size()) > config_.capacity)
    throw CheckpointError("instances: " + std::to_string(checkpoint.instances.size()) +
                          " instances exceed the capacity " + std::to_string(config_.capacity));
  // Build every instance first: a record that fails leaves nothing behind.
  std::vector<std::unique_ptr<Instance>> restored;
  std::set<std::string> ids;
  for (size_t i = 0; i < checkpoint.instances.size(); ++i) {
    const InstanceRecord& r = checkpoint.instances[i];
    const std::string field = "instances[" + std::to_string(i) + "]";
    try {
      ValidateId(r.id);
      if (!ids.insert(r.id).second)
        throw CommandError(ErrorCode::kDuplicateId, "id: '" + r.id + "' twice");
      if (r.t > checkpoint.sim_time + 1e-9 * (1.0 + std::abs(checkpoint.sim_time)))
        throw CommandError(ErrorCode::kInvalidState, "t: later than the checkpoint's sim_time");
      restored.push_back(Instance::Restore(r, wall_now));
    } catch (const CommandError& e) {
      throw CheckpointError(field + "." + e.what());
    }
  }
  tick_ = checkpoint.tick;
  sim_time_ = checkpoint.sim_time;
  for (auto& instance : restored) {
    Instance& added = fleet_.Add(std::move(instance));
    Publish(added);
    Emit(Severity::kInfo, EventKind::kSpawned, ErrorCode::kOk, added.id(),
         "restored from the checkpoint at t = " + models::FormatValue(sim_time_) + ": " +
             added.Snapshot().model + ", mode " + protocol::ToString(added.mode()) +
             (added.status() == InstanceStatus::kFault ? ", FAULT" : ""),
         wall_now);
  }
}

}  // namespace sleigh::server
