// The fleet and simulated time, driven by the simulation thread: applies fleet commands with
// typed results, advances every instance one tick, and publishes through the Transport.
// No clocks and no threads here: the caller passes dt and the wall time (ServerLoop in sleighd,
// the test directly), so the core is deterministic under test.
//
// Dispatch. A fleet command goes through one Handle: a topic sample about another server's
// instance is dropped (foreign_ids.h), a command about an instance whose plan is in flight
// waits behind it (plan_queue.h), and every other command is visited once, by type, to its
// handler (an exhaustive overload set: a command kind without a handler does not compile).
// A handler returns the reply or throws CommandError; Handle is the one place that replies and
// turns an error into a rejection, so a rejected command changes nothing, gets an
// EV_COMMAND_REJECTED event and, for a request, a reply with the error code. Notices (a finished
// plan, another server's catalogue entry, an untranslatable request) have their own Handle.
// World control is the loop's and has no way in here.
//
// Planning. A spawn with a goal, a goal and a parameter change of an instance with a goal need a
// controller built by MakePlan. Without a Planner (the default: tests, config checks) the world
// plans in place. With one (sleighd: a thread), it submits the PlanRequest and goes on: the
// instance keeps stepping in its previous mode (a spawn is not in the fleet yet, its id is
// reserved), and the command is applied and replied to when its PlanDone comes back, at the
// simulated time of that moment (the goal's forcing phase counts from the request). Later
// commands for that instance (or id) wait behind the plan and are applied after it, in their
// order; other instances and world control are not held up (the rules: plan_queue.h).
//
// Several servers, one fleet. Ids are unique across the servers of a domain: the transport posts
// what the catalogue shows of the other servers (CatalogueEntry); a spawn of an id that lives
// on another server is refused, generated ids skip those ids, a spawn race is settled by the two
// names, and other servers' samples are ignored (the rules: foreign_ids.h).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "sleigh/server/barrier.h"
#include "sleigh/server/checkpoint.h"
#include "sleigh/server/commands.h"
#include "sleigh/server/config.h"
#include "sleigh/server/fleet.h"
#include "sleigh/server/foreign_ids.h"
#include "sleigh/server/plan_queue.h"
#include "sleigh/server/planner.h"
#include "sleigh/server/request_keys.h"
#include "sleigh/server/transport.h"

namespace sleigh::server {

class World {
 public:
  World(const ServerConfig& config, Transport& transport);

  // Plans go to `planner` from now on (nullptr: planned in place). Not owned.
  void SetPlanner(Planner* planner) { planner_ = planner; }
  // UTC seconds (since 1970) at wall_now = 0, for the spawn time of catalogue entries
  // (InstanceInfo.spawned_utc; a spawn race keeps the older instance). 0 (tests): unknown.
  void SetUtcAtZero(double utc) { utc_at_zero_ = utc; }

  // Spawns config.fleet in order, planning in place (before the loop runs). Throws CommandError
  // "fleet[i].<field>: ..." on the first entry that cannot be spawned (nothing of it is left in
  // the fleet).
  void SpawnFleet(double wall_now);

  // Crash recovery (checkpoint.h; world_checkpoint.cc). Capture: the fleet, the tick and the
  // simulated time as plain data (the pace is the loop's to fill in); a copy, cheap enough for
  // the simulation thread once a second. Restore: in place of SpawnFleet, before the loop runs,
  // into an empty world: every recorded instance back (goals planned in place), the tick and
  // the simulated time as recorded, an EV_SPAWNED event "restored ..." per instance. Throws
  // CheckpointError "instances[i].<field>: ..." on the first record that cannot be restored,
  // and leaves the fleet empty then (never half a fleet).
  FleetCheckpoint Capture() const;
  void Restore(const FleetCheckpoint& checkpoint, double wall_now);

  // A fleet command; `origin`: where the reply goes (a request), or none (a topic sample).
  void Handle(const FleetCommand& command, const std::optional<RequestOrigin>& origin,
              double wall_now);
  // A notice; `origin` is that of the request an InvalidCommand stands for (replied with its code).
  void Handle(const Notice& notice, const std::optional<RequestOrigin>& origin, double wall_now);

  // Plans submitted and not back yet.
  size_t plans_pending() const { return plans_.pending(); }

  // One tick: the command watchdogs, then every running instance advances from sim_time() to
  // sim_time() + dt [s] (in fleet order; a fault stops only that instance), then states,
  // controller status and catalogue changes are published.
  void Tick(double dt, double wall_now);

  // Events and replies stamped with the current tick and times.
  void Emit(Severity severity, EventKind kind, ErrorCode code, const std::string& id,
            const std::string& text, double wall_now);
  // Stamped with the tick, the simulated time, this server and the request's op. The answer to
  // a keyed request is remembered and goes to the retries of its key that waited (request_keys.h).
  void Reply(const RequestOrigin& origin, protocol::Reply reply);
  // A request that carries an idempotency key, before it is dispatched: true to execute it, false
  // when it was answered here (a retry of an answered key: the first answer; another op under the
  // key: BAD_REQUEST; too many: CAPACITY) or waits for its key's first request.
  bool AdmitKeyed(const RequestOrigin& origin, double wall_now);
  // An error for `origin` (if any) and an EV_COMMAND_REJECTED event.
  void Reject(const std::optional<RequestOrigin>& origin, const std::string& id,
              const Result& result, double wall_now);

  // Writes every instance's catalogue entry again, unchanged (ServerLoop: a periodic refresh).
  void RepublishCatalogue();

  // When the world moves again after a pause (resume, or a step): watchdogs count from now.
  void RestartWatchdogs(double wall_now);

  // Lockstep. Every registered controller has answered the states of the current tick.
  bool BarrierComplete() const { return barrier_.Complete(tick_); }
  const Barrier& barrier() const { return barrier_; }
  // While a gated tick waits for its controllers: re-publishes the state of every instance whose
  // controller has not answered (a best-effort sample can be lost; controllers answer a repeated
  // state again, harmlessly), and drops the controllers silent for more than `timeout` [s] wall
  // (0 = never) with EV_CONTROLLER_DROPPED and zero torque.
  void LockstepWait(double wall_now, double timeout);

  uint64_t tick() const { return tick_; }
  double sim_time() const { return sim_time_; }
  const Fleet& fleet() const { return fleet_; }
  // Instances of the other servers.
  const ForeignIds& foreign() const { return foreign_; }
  const PlanQueue& plans() const { return plans_; }
  const ServerConfig& config() const { return config_; }
  Transport& transport() { return transport_; }

 private:
  using Origin = std::optional<RequestOrigin>;
  using Pending = PlanQueue::Pending;  // a command whose plan is being made
  // What a handler returns: the reply, or nothing when the reply comes with its plan.
  using Answer = std::optional<protocol::Reply>;

  // The handler of each fleet command; each throws CommandError and changes nothing when the
  // command is rejected.
  Answer Apply(const FleetCommand& command, const Origin& origin, double wall_now);
  Answer Spawn(const InstanceSpec& spec, const Origin& origin, double wall_now, bool in_place);
  Answer Kill(const std::string& id, double wall_now);
  Answer Reset(const ResetCommand& command, double wall_now);
  Answer SetParams(const SetParamsCommand& command, const Origin& origin, double wall_now);
  Answer List() const;
  Answer Torque(const TorqueCommand& command, double wall_now);
  Answer SetGoal(const GoalCommand& command, const Origin& origin, double wall_now);
  Answer WriterLost(const std::string& id, double wall_now);
  Answer RegisterController(const std::string& id, double wall_now);
  Answer UnregisterController(const std::string& id, double wall_now);

  // Notices.
  // A plan is back: applies (or rejects) its command, replies, then handles the commands that
  // waited behind it.
  void Finish(PlanOutcome& outcome, double wall_now);
  // A catalogue entry of another server; settles a spawn race (foreign_ids.h).
  void Foreign(const CatalogueEntry& entry, double wall_now);

  // Hands `request` to the planner; `pending` is completed when it returns.
  void Submit(PlanRequest request, Pending pending);
  protocol::Reply Added(std::unique_ptr<Instance> instance, const models::ParamMap& asked,
                        double wall_now);
  void GoalSet(Instance& instance, double wall_now);
  void ParamsChanged(Instance& instance, const models::ParamMap& asked, double wall_now);
  Instance& Require(const std::string& id);
  void Publish(Instance& instance);             // catalogue entry + current state
  void PublishEntry(const Instance& instance);  // catalogue entry, with this server's name
  // Takes `id` out of the barrier (if registered) with an event of `kind` saying `why`.
  void LeaveBarrier(const std::string& id, EventKind kind, const std::string& why, double wall_now);

  ServerConfig config_;
  Transport& transport_;
  Planner* planner_ = nullptr;
  Fleet fleet_;
  Barrier barrier_;     // lockstep controllers, by instance
  PlanQueue plans_;     // plans in flight, commands waiting behind them
  ForeignIds foreign_;  // ids the other servers hold
  RequestKeys keys_;    // idempotency keys and their answers
  uint64_t tick_ = 0;
  double sim_time_ = 0.0;  // [s]
  uint64_t event_seq_ = 0;
  double utc_at_zero_ = 0.0;  // [s]
};

}  // namespace sleigh::server
