// The simulation thread of sleighd: owns the World and the Scheduler, and is the only thread
// that touches them. Other threads (DDS readers, the signal thread) only Post commands or Stop;
// both wake the loop at once. Commands that arrive before a tick starts apply to that tick's
// interval (so an external torque takes effect from the tick after its arrival). Controllers
// are planned on the loop's planner thread (planner.h): a goal that takes a second to plan
// does not hold up the fleet's ticks; its command is applied when the plan is back.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sleigh/server/checkpoint.h"
#include "sleigh/server/commands.h"
#include "sleigh/server/config.h"
#include "sleigh/server/planner.h"
#include "sleigh/server/scheduler.h"
#include "sleigh/server/transport.h"
#include "sleigh/server/world.h"

namespace sleigh::server {

class ServerLoop {
 public:
  ServerLoop(const ServerConfig& config, Transport& transport);

  // Before Run only (the thread that will call Run).
  World& world() { return world_; }

  void Post(Envelope envelope);  // any thread
  void Stop();                   // any thread; Run returns after the current tick
  // Runs until Stop. Publishes a ServerInfo every second and the Clock every tick.
  void Run();

  // Seconds on the loop's steady clock (0 at construction).
  double Now() const;

  // Crash recovery (checkpoint.h). Before Run: from Run's start on, every `period` [s wall], and
  // once more when Run stops, `sink` gets a Capture() taken on this thread between ticks. The
  // sink must not block (sleighd hands it to the checkpoint writer's thread).
  void SetCheckpointSink(double period, std::function<void(FleetCheckpoint)> sink);
  // The world (World::Capture) and the scheduler's pace.
  FleetCheckpoint Capture() const;

 private:
  // Hands each kind of command to its owner: fleet commands and notices to the world, world
  // control to Control.
  void Dispatch(const Envelope& envelope, double now);
  // Pause, resume, step, rate: the scheduler's. Replied to with an event, a Clock and a
  // ServerInfo; a step when its last tick has run.
  void Control(const WorldControl& control, const std::optional<RequestOrigin>& origin, double now);
  // Each returns what changed (for the event), or nothing when it was rejected or replies later.
  std::optional<std::string> Step(const StepCommand& c, const std::optional<RequestOrigin>& origin,
                                  double now);
  std::optional<std::string> SetRate(const SetRateCommand& c,
                                     const std::optional<RequestOrigin>& origin, double now);
  // When the next tick may start: the scheduler's time, except that a gated (lockstep) tick also
  // needs its barrier complete and no plan in flight; +inf until then.
  double TickDueAt() const;
  bool GatedTickReady() const;
  void PublishClock(double now);
  void PublishServerInfo(double now);

  const std::chrono::steady_clock::time_point start_;
  World world_;
  Scheduler scheduler_;
  std::vector<std::pair<uint64_t, RequestOrigin>> step_replies_;  // (target tick, who asked)
  double checkpoint_period_ = 1.0;                                // [s] wall
  std::function<void(FleetCheckpoint)> checkpoint_sink_;          // empty: no checkpoints

  std::mutex mu_;
  std::condition_variable wake_;
  std::deque<Envelope> queue_;
  bool stop_ = false;
  // Controllers are built here, off this thread; finished plans come back through Post.
  // Declared last: destroyed (joined) first, while the queue it posts to still exists.
  ThreadPlanner planner_;
};

}  // namespace sleigh::server
