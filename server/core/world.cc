#include "sleigh/server/world.h"

#include <utility>

#include "sleigh/protocol/text.h"

namespace sleigh::server {
namespace {

std::string Describe(const models::ParamMap& values) {
  std::string s;
  for (const auto& [name, value] : values) s += (s.empty() ? "" : ",") + name + "=" + models::FormatValue(value);
  return s.empty() ? "defaults" : s;
}

// The instance id a command is about, for events.
struct TargetOf {
  std::string operator()(const SpawnCommand& c) const { return c.spec.id; }
  std::string operator()(const KillCommand& c) const { return c.id; }
  std::string operator()(const ResetCommand& c) const { return c.id; }
  std::string operator()(const SetParamsCommand& c) const { return c.id; }
  std::string operator()(const TorqueCommand& c) const { return c.id; }
  std::string operator()(const GoalCommand& c) const { return c.id; }
  std::string operator()(const TorqueWriterLost& c) const { return c.id; }
  std::string operator()(const RegisterControllerCommand& c) const { return c.id; }
  std::string operator()(const UnregisterControllerCommand& c) const { return c.id; }
  template <class Other>
  std::string operator()(const Other&) const { return ""; }
};

}  // namespace

World::World(const ServerConfig& config, Transport& transport)
    : config_(config), transport_(transport), foreign_(config.name) {}

void World::SpawnFleet(double wall_now) {
  for (size_t i = 0; i < config_.fleet.size(); ++i) {
    try {
      Spawn(config_.fleet[i], std::nullopt, wall_now, /*in_place=*/true);
    } catch (const CommandError& e) {
      throw CommandError(e.code(), "fleet[" + std::to_string(i) + "]." + e.what());
    }
  }
}

void World::Emit(Severity severity, EventKind kind, ErrorCode code, const std::string& id,
                 const std::string& text, double wall_now) {
  protocol::Event e;
  e.server = config_.name;
  e.seq = ++event_seq_;
  e.sim_time = sim_time_;
  e.wall_time = wall_now;
  e.severity = severity;
  e.kind = kind;
  e.code = code;
  e.id = id;
  // Event.text is string<255>: cut on a character boundary (a half UTF-8 character would make
  // every JSON printer of the event refuse it).
  e.text = text.size() > 255 ? text.substr(0, protocol::Utf8PrefixLength(text, 252)) + "..." : text;
  transport_.PublishEvent(e);
}

void World::Reply(const RequestOrigin& origin, protocol::Reply reply) {
  reply.server = config_.name;
  reply.op = origin.op;
  reply.tick = tick_;
  reply.sim_time = sim_time_;
  transport_.Reply(origin, reply);
}

void World::Reject(const std::optional<RequestOrigin>& origin, const std::string& id, const Result& result,
                   double wall_now) {
  Emit(Severity::kWarning, EventKind::kCommandRejected, result.code, id,
       std::string(protocol::ToString(result.code)) + ": " + result.message, wall_now);
  if (origin) {
    protocol::Reply reply;
    reply.code = result.code;
    reply.message = result.message;
    Reply(*origin, std::move(reply));
  }
}

Instance& World::Require(const std::string& id) {
  Instance* instance = fleet_.Find(id);
  if (instance == nullptr) throw CommandError(ErrorCode::kUnknownInstance, "id: no instance '" + id + "'");
  return *instance;
}

void World::Foreign(const CatalogueEntry& entry, double wall_now) {
  if (!foreign_.Learn(entry)) return;
  Instance* mine = fleet_.Find(entry.id);
  if (mine == nullptr) return;
  // A race: both servers spawned the id before either saw the other's entry.
  switch (SettleRace(config_.name, entry.server)) {
    case RaceVerdict::kKeep:
      Publish(*mine);  // restate it so the catalogue's newest entry is ours
      return;
    case RaceVerdict::kWithdraw:
      LeaveBarrier(entry.id, EventKind::kControllerUnregistered,
                   "instance withdrawn (kept by '" + entry.server + "')", wall_now);
      fleet_.Remove(entry.id);
      transport_.WithdrawInstance(entry.id);
      Emit(Severity::kWarning, EventKind::kKilled, ErrorCode::kDuplicateId, entry.id,
           "also spawned on server '" + entry.server +
               "' at the same moment; the server whose name sorts first keeps it",
           wall_now);
      return;
  }
}

bool World::ForeignTopicCommand(const Envelope& envelope) const {
  if (envelope.origin) return false;  // a request addressed to this server: it gets a reply
  std::string id;
  if (const auto* c = std::get_if<TorqueCommand>(&envelope.command)) id = c->id;
  else if (const auto* c = std::get_if<GoalCommand>(&envelope.command)) id = c->id;
  else if (const auto* c = std::get_if<TorqueWriterLost>(&envelope.command)) id = c->id;
  else return false;
  return foreign_.IgnoresSample(id, fleet_.Find(id) != nullptr);
}

void World::PublishEntry(const Instance& instance) {
  protocol::InstanceInfo entry = instance.Snapshot();
  entry.server = config_.name;
  transport_.PublishInstance(entry);
}

void World::Publish(Instance& instance) {
  PublishEntry(instance);
  transport_.PublishState(instance.View(tick_));
}

std::optional<protocol::Reply> World::Spawn(const InstanceSpec& spec, const std::optional<RequestOrigin>& origin,
                                      double wall_now, bool in_place) {
  size_t spawning = 0;
  for (const auto& [ticket, p] : pending_) spawning += p.kind == Pending::Kind::kSpawn;
  if (static_cast<int>(fleet_.size() + spawning) >= config_.capacity)
    throw CommandError(ErrorCode::kCapacity,
                       "the fleet is full (capacity " + std::to_string(config_.capacity) + ")");
  std::string id = spec.id;
  if (id.empty()) {
    // "<model>-<n>": the smallest n free in the fleet, not reserved by a spawn being planned and
    // not held by another server.
    for (size_t n = 1; id.empty() || fleet_.Find(id) != nullptr || waiting_.count(id) > 0 || foreign_.Holds(id);
         ++n)
      id = spec.model + "-" + std::to_string(n);
  }
  ValidateId(id);
  if (fleet_.Find(id) != nullptr) throw CommandError(ErrorCode::kDuplicateId, "id: '" + id + "' is already in the fleet");
  foreign_.RequireFree(id);
  auto instance = std::make_unique<Instance>(id, spec, config_.defaults, sim_time_, wall_now);
  if (!std::holds_alternative<control::NoGoal>(spec.goal)) {
    if (in_place || planner_ == nullptr) {
      instance->SetGoal(spec.goal, sim_time_);
    } else {
      Pending p;
      p.kind = Pending::Kind::kSpawn;
      p.id = id;
      p.origin = origin;
      p.goal = spec.goal;
      p.asked = spec.params;
      PlanRequest request = instance->RequestFor(spec.goal, sim_time_);
      p.staged = std::move(instance);
      Submit(std::move(request), std::move(p));
      return std::nullopt;
    }
  }
  return Added(std::move(instance), spec.params, wall_now);
}

protocol::Reply World::Added(std::unique_ptr<Instance> instance, const models::ParamMap& asked, double wall_now) {
  Instance& added = fleet_.Add(std::move(instance));
  Publish(added);
  Emit(Severity::kInfo, EventKind::kSpawned, ErrorCode::kOk, added.id(),
       added.Snapshot().model + " (" + Describe(asked) + "), mode " + protocol::ToString(added.mode()), wall_now);
  protocol::Reply reply;
  reply.id = added.id();
  return reply;
}

std::optional<protocol::Reply> World::SetGoal(Instance& instance, const control::Goal& goal,
                                        const std::optional<RequestOrigin>& origin) {
  if (std::holds_alternative<control::NoGoal>(goal)) {
    instance.ApplyGoal(goal, Plan{});
    return protocol::Reply{};
  }
  if (planner_ == nullptr) {
    instance.SetGoal(goal, sim_time_);
    return protocol::Reply{};
  }
  Pending p;
  p.kind = Pending::Kind::kGoal;
  p.id = instance.id();
  p.origin = origin;
  p.goal = goal;
  Submit(instance.RequestFor(goal, sim_time_), std::move(p));
  return std::nullopt;
}

std::optional<protocol::Reply> World::SetParams(Instance& instance, const models::ParamMap& params,
                                          const std::optional<RequestOrigin>& origin, double wall_now) {
  auto model = instance.PrepareParams(params);
  const control::Goal& goal = instance.goal();
  if (std::holds_alternative<control::NoGoal>(goal) || planner_ == nullptr) {
    Plan plan = std::holds_alternative<control::NoGoal>(goal) ? Plan{} : MakePlan(instance.RequestFor(goal, sim_time_, *model));
    instance.ApplyParams(std::move(model), std::move(plan), sim_time_);
    Publish(instance);
    Emit(Severity::kInfo, EventKind::kParamsChanged, ErrorCode::kOk, instance.id(), Describe(params), wall_now);
    return protocol::Reply{};
  }
  Pending p;
  p.kind = Pending::Kind::kParams;
  p.id = instance.id();
  p.origin = origin;
  p.goal = goal;
  p.asked = params;
  PlanRequest request = instance.RequestFor(goal, sim_time_, *model);
  p.model = std::move(model);
  Submit(std::move(request), std::move(p));
  return std::nullopt;
}

void World::GoalSet(Instance& instance, double wall_now) {
  PublishEntry(instance);
  if (instance.has_controller())
    transport_.PublishControllerStatus(instance.id(), sim_time_, instance.ControllerStatus());
  Emit(Severity::kInfo, EventKind::kGoalSet, ErrorCode::kOk, instance.id(), control::GoalKind(instance.goal()),
       wall_now);
}

void World::Submit(PlanRequest request, Pending pending) {
  const uint64_t ticket = ++next_ticket_;
  waiting_[pending.id];  // later commands for this id wait behind the plan
  pending_.emplace(ticket, std::move(pending));
  planner_->Submit(ticket, std::move(request));
}

void World::Finish(PlanOutcome& outcome, double wall_now) {
  const auto it = pending_.find(outcome.ticket);
  if (it == pending_.end()) return;  // not ours
  Pending p = std::move(it->second);
  pending_.erase(it);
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
        Publish(instance);
        Emit(Severity::kInfo, EventKind::kParamsChanged, ErrorCode::kOk, p.id, Describe(p.asked), wall_now);
        break;
      }
    }
    if (p.origin) Reply(*p.origin, std::move(reply));
  } catch (const CommandError& e) {
    Reject(p.origin, p.id, Result{e.code(), e.what()}, wall_now);
  } catch (const std::exception& e) {
    Reject(p.origin, p.id, Result{ErrorCode::kInternal, std::string("unexpected: ") + e.what()}, wall_now);
  }
  Release(p.id, wall_now);
}

void World::Release(const std::string& id, double wall_now) {
  const auto it = waiting_.find(id);
  if (it == waiting_.end()) return;
  std::deque<Envelope> queue = std::move(it->second);
  waiting_.erase(it);
  while (!queue.empty()) {
    const Envelope next = std::move(queue.front());
    queue.pop_front();
    Handle(next, wall_now);
    const auto again = waiting_.find(id);
    if (again != waiting_.end()) {  // it started a plan of its own: the rest waits behind that
      for (auto& e : queue) again->second.push_back(std::move(e));
      return;
    }
  }
}

void World::Handle(const Envelope& envelope, double wall_now) {
  if (const auto* done = std::get_if<PlanDone>(&envelope.command)) {
    if (done->outcome != nullptr) Finish(*done->outcome, wall_now);
    return;
  }
  if (const auto* entry = std::get_if<CatalogueEntry>(&envelope.command)) {
    Foreign(*entry, wall_now);
    return;
  }
  if (ForeignTopicCommand(envelope)) return;
  const std::string target = std::visit(TargetOf{}, envelope.command);
  if (const auto it = waiting_.find(target); !target.empty() && it != waiting_.end()) {
    if (it->second.size() < kMaxWaiting) {
      it->second.push_back(envelope);
    } else {
      Reject(envelope.origin, target,
             {ErrorCode::kBadRequest, "id: '" + target + "' has " + std::to_string(kMaxWaiting) +
                                          " commands waiting behind its plan; try again when it is done"},
             wall_now);
    }
    return;
  }
  std::optional<protocol::Reply> reply;
  try {
    reply = Apply(envelope, wall_now);
  } catch (const CommandError& e) {
    Reject(envelope.origin, target, Result{e.code(), e.what()}, wall_now);
    return;
  } catch (const std::exception& e) {
    Reject(envelope.origin, target, Result{ErrorCode::kInternal, std::string("unexpected: ") + e.what()}, wall_now);
    return;
  }
  if (reply && envelope.origin) Reply(*envelope.origin, std::move(*reply));
}

std::optional<protocol::Reply> World::Apply(const Envelope& envelope, double wall_now) {
  protocol::Reply reply;
  const Command& command = envelope.command;
  if (const auto* c = std::get_if<SpawnCommand>(&command)) {
    return Spawn(c->spec, envelope.origin, wall_now, /*in_place=*/false);
  } else if (const auto* c = std::get_if<KillCommand>(&command)) {
    Require(c->id);
    LeaveBarrier(c->id, EventKind::kControllerUnregistered, "instance killed", wall_now);
    fleet_.Remove(c->id);
    transport_.RemoveInstance(c->id);
    Emit(Severity::kInfo, EventKind::kKilled, ErrorCode::kOk, c->id, "killed", wall_now);
  } else if (const auto* c = std::get_if<ResetCommand>(&command)) {
    Instance& instance = Require(c->id);
    instance.Reset(c->init, sim_time_);
    Publish(instance);
    Emit(Severity::kInfo, EventKind::kReset, ErrorCode::kOk, c->id, "reset (" + Describe(c->init) + ")", wall_now);
  } else if (const auto* c = std::get_if<SetParamsCommand>(&command)) {
    return SetParams(Require(c->id), c->params, envelope.origin, wall_now);
  } else if (std::holds_alternative<ListCommand>(command)) {
    reply.ids = fleet_.Ids();
  } else if (const auto* c = std::get_if<TorqueCommand>(&command)) {
    Instance& instance = Require(c->id);
    // Before the checks: a rejected torque still answers (barrier.h), so a fleet in lockstep does
    // not stall on one bad value; the instance keeps its torque and the rejection is an event.
    barrier_.Answer(c->id, c->answers, tick_, wall_now);
    const ControlMode before = instance.mode();
    if (instance.CommandTorque(c->tau, c->source, wall_now))
      Emit(Severity::kInfo, EventKind::kGoalCancelled, ErrorCode::kOk, c->id,
           std::string("torque command took over from the ") + protocol::ToString(before) + " controller", wall_now);
    if (before != instance.mode()) PublishEntry(instance);
  } else if (const auto* c = std::get_if<GoalCommand>(&command)) {
    Instance& instance = Require(c->id);
    auto done = SetGoal(instance, c->goal, envelope.origin);
    if (done) GoalSet(instance, wall_now);
    return done;
  } else if (const auto* c = std::get_if<TorqueWriterLost>(&command)) {
    Instance* instance = fleet_.Find(c->id);
    if (instance != nullptr && instance->LoseTorqueWriter())
      Emit(Severity::kWarning, EventKind::kTorqueWriterLost, ErrorCode::kOk, c->id,
           "torque writer lost (liveliness lapsed or writer gone): zero torque", wall_now);
    LeaveBarrier(c->id, EventKind::kControllerDropped, "its torque writer's liveliness lapsed", wall_now);
  } else if (const auto* c = std::get_if<RegisterControllerCommand>(&command)) {
    Instance& instance = Require(c->id);
    if (!instance.Snapshot().actuated)
      throw CommandError(ErrorCode::kNotActuated, "id: '" + c->id + "' has no actuator to control");
    if (barrier_.Register(c->id, wall_now))  // again: already registered, nothing changes
      Emit(Severity::kInfo, EventKind::kControllerRegistered, ErrorCode::kOk, c->id,
           "lockstep controller registered (" + std::to_string(barrier_.size()) + " in the barrier)", wall_now);
  } else if (const auto* c = std::get_if<UnregisterControllerCommand>(&command)) {
    Require(c->id);
    if (!barrier_.Registered(c->id))
      throw CommandError(ErrorCode::kBadRequest, "id: '" + c->id + "' has no registered controller");
    LeaveBarrier(c->id, EventKind::kControllerUnregistered, "unregistered", wall_now);
  } else if (const auto* c = std::get_if<InvalidCommand>(&command)) {
    throw CommandError(c->code, c->message);
  } else {
    throw CommandError(ErrorCode::kBadRequest, "world control is not a fleet command");
  }
  return reply;
}

void World::Tick(double dt, double wall_now) {
  const double t_to = sim_time_ + dt;
  for (const auto& instance : fleet_.instances()) {
    if (instance->ExpireCommand(wall_now))
      Emit(Severity::kWarning, EventKind::kCommandTimeout, ErrorCode::kOk, instance->id(),
           "no torque command within the command timeout: zero torque", wall_now);
    const bool advanced = instance->Advance(t_to);
    if (instance->TakeSaturation())
      Emit(Severity::kWarning, EventKind::kTorqueSaturated, ErrorCode::kOk, instance->id(),
           std::string("the ") + protocol::ToString(instance->mode()) + " controller asked for more than the torque limit " +
               models::FormatValue(instance->torque_limit()) + " N m: saturated (reported once per goal)",
           wall_now);
    if (!advanced) {
      Emit(Severity::kError, EventKind::kFault, ErrorCode::kFaulted, instance->id(),
           "integration failed at t = " + models::FormatValue(instance->time()) + ": " + instance->fault_reason(),
           wall_now);
      // It is no longer stepped, so nothing it answers moves it: the fleet must not wait for it.
      LeaveBarrier(instance->id(), EventKind::kControllerDropped, "instance faulted", wall_now);
      PublishEntry(*instance);
      transport_.PublishState(instance->View(tick_ + 1));  // once, with status FAULT
    }
  }
  sim_time_ = t_to;
  ++tick_;
  barrier_.Restart(wall_now);
  const bool states = tick_ % static_cast<uint64_t>(config_.state_decimation) == 0;
  const bool statuses = tick_ % static_cast<uint64_t>(config_.status_decimation) == 0;
  for (const auto& instance : fleet_.instances()) {
    if (instance->status() == InstanceStatus::kFault) continue;
    // A registered controller answers every tick, so it must see every state.
    if (states || (!barrier_.empty() && barrier_.Registered(instance->id())))
      transport_.PublishState(instance->View(tick_));
    if (statuses && instance->has_controller())
      transport_.PublishControllerStatus(instance->id(), sim_time_, instance->ControllerStatus());
  }
}

void World::LeaveBarrier(const std::string& id, EventKind kind, const std::string& why, double wall_now) {
  if (!barrier_.Unregister(id)) return;
  Emit(kind == EventKind::kControllerDropped ? Severity::kWarning : Severity::kInfo, kind, ErrorCode::kOk, id,
       "lockstep controller left the barrier: " + why + " (" + std::to_string(barrier_.size()) + " left)", wall_now);
}

void World::LockstepWait(double wall_now, double timeout) {
  for (const std::string& id : barrier_.Expire(tick_, wall_now, timeout)) {
    // Its streamed torque is zeroed as if its writer were lost (a held torque request stays).
    Instance* instance = fleet_.Find(id);
    const bool zeroed = instance != nullptr && instance->LoseTorqueWriter();
    Emit(Severity::kWarning, EventKind::kControllerDropped, ErrorCode::kOk, id,
         "lockstep controller dropped: no answer to tick " + std::to_string(tick_) + " within " +
             models::FormatValue(timeout) + " s" + (zeroed ? "; zero torque" : ""),
         wall_now);
  }
  for (const std::string& id : barrier_.Unanswered(tick_)) {
    if (Instance* instance = fleet_.Find(id)) transport_.PublishState(instance->View(tick_));
    else LeaveBarrier(id, EventKind::kControllerUnregistered, "its instance is gone", wall_now);  // never wait for it
  }
}

void World::RepublishCatalogue() {
  for (const auto& instance : fleet_.instances()) PublishEntry(*instance);
}

void World::RestartWatchdogs(double wall_now) {
  for (const auto& instance : fleet_.instances()) instance->RestartWatchdog(wall_now);
}

}  // namespace sleigh::server
