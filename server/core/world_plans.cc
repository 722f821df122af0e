// World's plan outcomes and other servers' catalogue entries (world.h): a plan that finishes
// applies its spawn, goal or parameters and releases the commands that waited behind it; an entry
// from another server may settle a spawn race.
#include <cmath>
#include <optional>
#include <utility>

#include "sleigh/protocol/text.h"
#include "sleigh/server/world.h"

namespace sleigh::server {
namespace {

constexpr double kClientTimeout = 3.0;  // [s] the client library's default request timeout

}  // namespace

void World::Submit(PlanRequest request, Pending pending) {
  if (const std::string full = plans_.Admits(pending.origin); !full.empty())
    throw CommandError(ErrorCode::kCapacity, full);
  const uint64_t ticket = plans_.Start(std::move(pending));
  planner_->Submit(ticket, std::move(request));
}

void World::Finish(PlanOutcome& outcome, double wall_now) {
  std::optional<Pending> finished = plans_.Finish(outcome.ticket);
  if (!finished) return;  // not ours
  Pending& p = *finished;
  try {
    if (!outcome.result.ok()) throw CommandError(outcome.result.code, outcome.result.message);
    protocol::Reply reply;
    switch (p.kind) {
      case Pending::Kind::kSpawn:
        // Another server may have taken the id while this one was planning.
        foreign_.RequireFree(p.id);
        // It starts now, in its initial state; the goal counts from the request.
        p.staged->StartAt(sim_time_, wall_now);
        p.staged->ApplyGoal(p.goal, std::move(outcome.plan));
        reply = Added(std::move(p.staged), p.asked, wall_now);
        break;
      case Pending::Kind::kGoal: {
        Instance& instance = Require(p.id);  // it waited: still there, unless it faulted
        instance.ApplyGoal(p.goal, std::move(outcome.plan));
        GoalSet(instance, wall_now);
        break;
      }
      case Pending::Kind::kParams: {
        Instance& instance = Require(p.id);
        instance.ApplyParams(std::move(p.model), std::move(outcome.plan), sim_time_);
        ParamsChanged(instance, p.asked, wall_now);
        break;
      }
    }
    // A client gives up after its timeout (3 s by default) and may retry: that it was applied
    // all the same must not go unsaid.
    const double late = wall_now - p.requested_wall;
    if (p.origin && late > kClientTimeout)
      Emit(Severity::kWarning,
           p.kind == Pending::Kind::kSpawn  ? EventKind::kSpawned
           : p.kind == Pending::Kind::kGoal ? EventKind::kGoalSet
                                            : EventKind::kParamsChanged,
           ErrorCode::kOk, p.id,
           "applied " + models::FormatValue(std::round(late)) +
               " s after the request (a client's default timeout is " +
               models::FormatValue(kClientTimeout) +
               " s): a client that timed out meanwhile finds it done",
           wall_now);
    if (p.origin) Reply(*p.origin, std::move(reply));
  } catch (const CommandError& e) {
    Reject(p.origin, p.id, Result{e.code(), e.what()}, wall_now);
  } catch (const std::exception& e) {
    Reject(p.origin, p.id, Result{ErrorCode::kInternal, std::string("unexpected: ") + e.what()},
           wall_now);
  }
  // The commands that waited behind the plan, in their order (a new plan holds the rest).
  while (std::optional<PlanQueue::Waiting> next = plans_.NextReleased(p.id))
    Handle(next->command, next->origin, wall_now);
}

void World::Foreign(const CatalogueEntry& entry, double wall_now) {
  if (!foreign_.Learn(entry)) return;
  Instance* mine = fleet_.Find(entry.id);
  if (mine == nullptr) return;
  // A race: both servers spawned the id before either saw the other's entry, or this one was
  // not seen for a while (stalled past its lease) and the other spawned the id meanwhile.
  const double mine_utc = mine->spawned_utc(), theirs_utc = entry.spawned_utc;
  const bool true_race =
      !(mine_utc > 0.0 && theirs_utc > 0.0) || std::abs(mine_utc - theirs_utc) <= kRaceWindow;
  switch (SettleRace(config_.name, mine_utc, entry.server, theirs_utc)) {
    case RaceVerdict::kKeep:
      Publish(*mine);  // restate it so the catalogue's newest entry is ours
      return;
    case RaceVerdict::kWithdraw:
      LeaveBarrier(entry.id, EventKind::kControllerUnregistered,
                   "instance withdrawn (kept by '" + entry.server + "')", wall_now);
      fleet_.Remove(entry.id);
      transport_.WithdrawInstance(entry.id);
      Emit(Severity::kWarning, EventKind::kKilled, ErrorCode::kDuplicateId, entry.id,
           true_race ? "also spawned on server '" + entry.server +
                           "' at the same moment; the server whose name sorts first keeps it"
                     : "server '" + entry.server + "' has held it since " +
                           models::FormatValue(mine_utc - theirs_utc) +
                           " s before this copy was spawned (while that server could not be seen); "
                           "the older keeps it",
           wall_now);
      return;
  }
}

}  // namespace sleigh::server
