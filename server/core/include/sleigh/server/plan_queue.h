// The World's planning bookkeeping: the plans handed to the Planner and not back yet (by
// ticket), and the commands that wait behind an instance's plan. Pure bookkeeping (no planner,
// no clocks, no threads): the World submits the request, applies the plan when it is back and
// replies; this class only says who waits for what, and in which order.
//
// Rules:
//   * One plan per id at a time. From Start until Finish the id is held (Holds): every later
//     command about it waits (Wait) and is applied after the plan, in arrival order. Other ids,
//     and world control, are not held up.
//   * A spawn being planned is not in the fleet yet; holding its id reserves it (generated ids
//     skip held ids), and the fleet's capacity counts it (spawning).
//   * At most kMaxWaiting commands wait behind one plan; Wait refuses the next (the World rejects
//     it with BAD_REQUEST), so a flood of samples for one instance cannot grow the queue without
//     bound.
//   * When the plan is back (Finish), its id is no longer held and the commands that waited are
//     released one at a time (NextReleased), for the World to handle as if they had just
//     arrived. If one of them starts a new plan of the id, the rest waits behind that plan,
//     still in order (NextReleased says none is left until that one is back).
//   * An outcome whose ticket is not pending (not ours) is ignored: Finish returns nothing.
//   * Plans run one at a time (0.2-0.9 s for a shooting plan), so in flight they are bounded:
//     at most kMaxPlansPerClient of one client (by its request writer; topic samples count as
//     one client) and kMaxPlans in all. Admits says whether one more may start; the World
//     refuses the command otherwise with CAPACITY, at once (20 queued plans of one client used
//     to make every other client's goal time out, and were applied 16 s later).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "sleigh/server/commands.h"
#include "sleigh/server/instance.h"

namespace sleigh::server {

class PlanQueue {
 public:
  // A command whose plan is being made: what the World needs to finish it.
  struct Pending {
    enum class Kind { kSpawn, kGoal, kParams } kind = Kind::kGoal;
    std::string id;
    std::optional<RequestOrigin> origin;
    control::Goal goal;                    // spawn, goal: what was planned
    std::unique_ptr<Instance> staged;      // spawn: validated, not in the fleet yet
    std::unique_ptr<models::Model> model;  // params: the model of the new parameters
    models::ParamMap asked;                // spawn, params: as given (for the event)
    double requested_wall = 0.0;           // [s] wall time of the request (a late plan says so)
  };
  // A command that waits behind a plan.
  struct Waiting {
    FleetCommand command;
    std::optional<RequestOrigin> origin;
  };

  // Commands that may wait behind one plan, at most.
  static constexpr size_t kMaxWaiting = 1024;
  // Plans in flight, at most: of one client, and in all (8 shooting plans: about 2-7 s).
  static constexpr size_t kMaxPlansPerClient = 2;
  static constexpr size_t kMaxPlans = 8;

  // Why one more plan for `origin` (none: a topic sample) cannot start, or "".
  std::string Admits(const std::optional<RequestOrigin>& origin) const;

  // Records `pending` (whose id is not held) and returns its ticket, for the Planner; holds its id.
  uint64_t Start(Pending pending);
  // A plan of `id` is in flight: commands about `id` must Wait.
  bool Holds(const std::string& id) const;
  // Queues `waiting` behind the plan of `id`, which must be held. False, and nothing queued, when
  // kMaxWaiting commands wait already.
  bool Wait(const std::string& id, Waiting waiting);

  // The plan of `ticket` is back: takes its command out and stops holding its id. Nothing when
  // the ticket is not pending.
  std::optional<Pending> Finish(uint64_t ticket);
  // The next command that waited behind the finished plan of `id`, in arrival order; nothing
  // when none is left or when `id` is held again (a released command started a new plan).
  std::optional<Waiting> NextReleased(const std::string& id);

  // Plans in flight; of them, spawns.
  size_t pending() const { return pending_.size(); }
  size_t spawning() const;
  // Commands waiting behind the plan of `id` (held or being released).
  size_t waiting(const std::string& id) const;

 private:
  // The commands of one id: waiting while its plan is in flight, then released.
  struct Line {
    bool planning = false;
    std::deque<Waiting> waiting;
  };

  uint64_t last_ticket_ = 0;
  std::map<uint64_t, Pending> pending_;  // by ticket
  std::map<std::string, Line> lines_;    // by id; only ids held or with commands left to release
};

}  // namespace sleigh::server
