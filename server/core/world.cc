#include "sleigh/server/world.h"

#include <cmath>
#include <utility>

#include "sleigh/protocol/overloaded.h"
#include "sleigh/protocol/text.h"

namespace sleigh::server {
namespace {

using protocol::Overloaded;

std::string Describe(const models::ParamMap& values) {
  std::string s;
  for (const auto& [name, value] : values)
    s += (s.empty() ? "" : ",") + name + "=" + models::FormatValue(value);
  return s.empty() ? "defaults" : s;
}

// What the dispatch needs of a fleet command before its handler: the instance it is about (for
// events and the plan queue; empty: the fleet, or a spawn that lets the server pick) and whether,
// coming without an origin, it is a topic sample (torque, goal, a lost torque writer), which is
// another server's business when that server holds the instance.
struct Subject {
  std::string id;
  bool sample = false;
};
Subject SubjectOf(const FleetCommand& command) {
  // clang-format off
  const Overloaded subject_of{
      [](const SpawnCommand& c) { return Subject{c.spec.id, false}; },
      [](const KillCommand& c) { return Subject{c.id, false}; },
      [](const ResetCommand& c) { return Subject{c.id, false}; },
      [](const SetParamsCommand& c) { return Subject{c.id, false}; },
      [](const ListCommand&) { return Subject{"", false}; },
      [](const TorqueCommand& c) { return Subject{c.id, true}; },
      [](const GoalCommand& c) { return Subject{c.id, true}; },
      [](const TorqueWriterLost& c) { return Subject{c.id, true}; },
      [](const RegisterControllerCommand& c) { return Subject{c.id, false}; },
      [](const UnregisterControllerCommand& c) { return Subject{c.id, false}; },
  };
  // clang-format on
  return std::visit(subject_of, command);
}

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

// ---- Dispatch --------------------------------------------------------------------------------

void World::Handle(const FleetCommand& command, const Origin& origin, double wall_now) {
  const Subject subject = SubjectOf(command);
  // a sample about another server's instance is that server's business: no event
  if (!origin && subject.sample &&
      foreign_.IgnoresSample(subject.id, fleet_.Find(subject.id) != nullptr))
    return;
  // an instance (or reserved id) whose plan is in flight: the command waits behind it, or is
  // refused
  if (!subject.id.empty() && plans_.Holds(subject.id)) {
    if (!plans_.Wait(subject.id, {command, origin}))
      Reject(origin, subject.id,
             {ErrorCode::kBadRequest,
              "id: '" + subject.id + "' has " + std::to_string(PlanQueue::kMaxWaiting) +
                  " commands waiting behind its plan; try again when it is done"},
             wall_now);
    return;
  }
  // its handler; the one place that replies and turns an error into a rejection
  Answer answer;
  try {
    answer = Apply(command, origin, wall_now);
  } catch (const CommandError& e) {
    Reject(origin, subject.id, Result{e.code(), e.what()}, wall_now);
    return;
  } catch (const std::exception& e) {
    Reject(origin, subject.id, Result{ErrorCode::kInternal, std::string("unexpected: ") + e.what()},
           wall_now);
    return;
  }
  if (answer && origin) Reply(*origin, std::move(*answer));
}

World::Answer World::Apply(const FleetCommand& command, const Origin& origin, double wall_now) {
  // clang-format off
  const Overloaded apply{
      [&](const SpawnCommand& c) { return Spawn(c.spec, origin, wall_now, /*in_place=*/false); },
      [&](const KillCommand& c) { return Kill(c.id, wall_now); },
      [&](const ResetCommand& c) { return Reset(c, wall_now); },
      [&](const SetParamsCommand& c) { return SetParams(c, origin, wall_now); },
      [&](const ListCommand&) { return List(); },
      [&](const TorqueCommand& c) { return Torque(c, wall_now); },
      [&](const GoalCommand& c) { return SetGoal(c, origin, wall_now); },
      [&](const TorqueWriterLost& c) { return WriterLost(c.id, wall_now); },
      [&](const RegisterControllerCommand& c) { return RegisterController(c.id, wall_now); },
      [&](const UnregisterControllerCommand& c) { return UnregisterController(c.id, wall_now); },
  };
  // clang-format on
  return std::visit(apply, command);
}

void World::Handle(const Notice& notice, const Origin& origin, double wall_now) {
  std::visit(Overloaded{
                 [&](const PlanDone& done) {
                   if (done.outcome != nullptr) Finish(*done.outcome, wall_now);
                 },
                 [&](const CatalogueEntry& entry) { Foreign(entry, wall_now); },
                 [&](const InvalidCommand& invalid) {
                   Reject(origin, "", Result{invalid.code, invalid.message}, wall_now);
                 },
             },
             notice);
}

// ---- Events, replies, catalogue entries ------------------------------------------------------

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
  if (!origin.key.empty())
    for (const RequestOrigin& retry : keys_.Answered(origin, reply)) transport_.Reply(retry, reply);
}

bool World::AdmitKeyed(const RequestOrigin& origin, double wall_now) {
  const RequestKeys::Seen seen = keys_.Admit(origin);
  switch (seen.verdict) {
    case RequestKeys::Verdict::kNew:
      return true;
    case RequestKeys::Verdict::kAnswered:
      transport_.Reply(origin, *seen.answer);  // as first sent: its tick and time say when
      return false;
    case RequestKeys::Verdict::kInFlight:
      return false;
    case RequestKeys::Verdict::kMismatch:
      Reject(origin, "",
             {ErrorCode::kBadRequest, "key: '" + origin.key + "' names a " +
                                          protocol::ToString(seen.first_op) +
                                          " request; a key names one request"},
             wall_now);
      return false;
    case RequestKeys::Verdict::kCapacity:
      Reject(origin, "",
             {ErrorCode::kCapacity, "key: '" + origin.key +
                                        "': too many requests of this key at "
                                        "once, or too many keys in flight; try again"},
             wall_now);
      return false;
  }
  return false;
}

void World::Reject(const Origin& origin, const std::string& id, const Result& result,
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

void World::PublishEntry(const Instance& instance) {
  protocol::InstanceInfo entry = instance.Snapshot();
  entry.server = config_.name;
  transport_.PublishInstance(entry);
}

void World::Publish(Instance& instance) {
  PublishEntry(instance);
  transport_.PublishState(instance.View(tick_));
}

// ---- Fleet commands --------------------------------------------------------------------------

Instance& World::Require(const std::string& id) {
  Instance* instance = fleet_.Find(id);
  if (instance == nullptr)
    throw CommandError(ErrorCode::kUnknownInstance, "id: no instance '" + id + "'");
  return *instance;
}

World::Answer World::Spawn(const InstanceSpec& spec, const Origin& origin, double wall_now,
                           bool in_place) {
  if (static_cast<int>(fleet_.size() + plans_.spawning()) >= config_.capacity)
    throw CommandError(ErrorCode::kCapacity,
                       "the fleet is full (capacity " + std::to_string(config_.capacity) + ")");
  std::string id = spec.id;
  if (id.empty()) {
    // "<model>-<n>": the smallest n free in the fleet, not reserved by a spawn being planned and
    // not held by another server.
    for (size_t n = 1;
         id.empty() || fleet_.Find(id) != nullptr || plans_.Holds(id) || foreign_.Holds(id); ++n)
      id = spec.model + "-" + std::to_string(n);
  }
  ValidateId(id);
  if (fleet_.Find(id) != nullptr)
    throw CommandError(ErrorCode::kDuplicateId, "id: '" + id + "' is already in the fleet");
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
      p.requested_wall = wall_now;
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

protocol::Reply World::Added(std::unique_ptr<Instance> instance, const models::ParamMap& asked,
                             double wall_now) {
  Instance& added = fleet_.Add(std::move(instance));
  if (utc_at_zero_ > 0.0) added.SetSpawnedUtc(utc_at_zero_ + wall_now);
  Publish(added);
  Emit(Severity::kInfo, EventKind::kSpawned, ErrorCode::kOk, added.id(),
       added.Snapshot().model + " (" + Describe(asked) + "), mode " +
           protocol::ToString(added.mode()),
       wall_now);
  protocol::Reply reply;
  reply.id = added.id();
  return reply;
}

World::Answer World::Kill(const std::string& id, double wall_now) {
  Require(id);
  LeaveBarrier(id, EventKind::kControllerUnregistered, "instance killed", wall_now);
  fleet_.Remove(id);
  transport_.RemoveInstance(id);
  Emit(Severity::kInfo, EventKind::kKilled, ErrorCode::kOk, id, "killed", wall_now);
  return protocol::Reply{};
}

World::Answer World::Reset(const ResetCommand& c, double wall_now) {
  Instance& instance = Require(c.id);
  instance.Reset(c.init, sim_time_);
  Publish(instance);
  Emit(Severity::kInfo, EventKind::kReset, ErrorCode::kOk, c.id, "reset (" + Describe(c.init) + ")",
       wall_now);
  return protocol::Reply{};
}

World::Answer World::SetParams(const SetParamsCommand& c, const Origin& origin, double wall_now) {
  Instance& instance = Require(c.id);
  auto model = instance.PrepareParams(c.params);
  const control::Goal& goal = instance.goal();
  if (std::holds_alternative<control::NoGoal>(goal) || planner_ == nullptr) {
    Plan plan = std::holds_alternative<control::NoGoal>(goal)
                    ? Plan{}
                    : MakePlan(instance.RequestFor(goal, sim_time_, *model));
    instance.ApplyParams(std::move(model), std::move(plan), sim_time_);
    ParamsChanged(instance, c.params, wall_now);
    return protocol::Reply{};
  }
  Pending p;
  p.kind = Pending::Kind::kParams;
  p.id = instance.id();
  p.origin = origin;
  p.requested_wall = wall_now;
  p.goal = goal;
  p.asked = c.params;
  PlanRequest request = instance.RequestFor(goal, sim_time_, *model);
  p.model = std::move(model);
  Submit(std::move(request), std::move(p));
  return std::nullopt;
}

void World::ParamsChanged(Instance& instance, const models::ParamMap& asked, double wall_now) {
  Publish(instance);
  Emit(Severity::kInfo, EventKind::kParamsChanged, ErrorCode::kOk, instance.id(), Describe(asked),
       wall_now);
}

World::Answer World::List() const {
  protocol::Reply reply;
  reply.ids = fleet_.Ids();
  return reply;
}

World::Answer World::Torque(const TorqueCommand& c, double wall_now) {
  Instance& instance = Require(c.id);
  // Before the checks: a rejected torque still answers (barrier.h), so a fleet in lockstep does
  // not stall on one bad value; the instance keeps its torque and the rejection is an event.
  barrier_.Answer(c.id, c.answers, tick_, wall_now);
  const ControlMode before = instance.mode();
  if (instance.CommandTorque(c.tau, c.source, wall_now))
    Emit(Severity::kInfo, EventKind::kGoalCancelled, ErrorCode::kOk, c.id,
         std::string("torque command took over from the ") + protocol::ToString(before) +
             " controller",
         wall_now);
  if (before != instance.mode()) PublishEntry(instance);
  return protocol::Reply{};
}

World::Answer World::SetGoal(const GoalCommand& c, const Origin& origin, double wall_now) {
  Instance& instance = Require(c.id);
  if (std::holds_alternative<control::NoGoal>(c.goal)) {
    instance.ApplyGoal(c.goal, Plan{});
  } else if (planner_ == nullptr) {
    instance.SetGoal(c.goal, sim_time_);
  } else {
    Pending p;
    p.kind = Pending::Kind::kGoal;
    p.id = instance.id();
    p.origin = origin;
    p.requested_wall = wall_now;
    p.goal = c.goal;
    PlanRequest request = instance.RequestFor(c.goal, sim_time_);
    Submit(std::move(request), std::move(p));
    return std::nullopt;
  }
  GoalSet(instance, wall_now);
  return protocol::Reply{};
}

void World::GoalSet(Instance& instance, double wall_now) {
  PublishEntry(instance);
  if (instance.has_controller())
    transport_.PublishControllerStatus(instance.id(), sim_time_, instance.ControllerStatus());
  Emit(Severity::kInfo, EventKind::kGoalSet, ErrorCode::kOk, instance.id(),
       control::GoalKind(instance.goal()), wall_now);
}

World::Answer World::WriterLost(const std::string& id, double wall_now) {
  Instance* instance = fleet_.Find(id);
  if (instance != nullptr && instance->LoseTorqueWriter())
    Emit(Severity::kWarning, EventKind::kTorqueWriterLost, ErrorCode::kOk, id,
         "torque writer lost (liveliness lapsed or writer gone): zero torque", wall_now);
  LeaveBarrier(id, EventKind::kControllerDropped, "its torque writer's liveliness lapsed",
               wall_now);
  return protocol::Reply{};
}

World::Answer World::RegisterController(const std::string& id, double wall_now) {
  Instance& instance = Require(id);
  if (!instance.Snapshot().actuated)
    throw CommandError(ErrorCode::kNotActuated, "id: '" + id + "' has no actuator to control");
  if (barrier_.Register(id, wall_now))  // again: already registered, nothing changes
    Emit(Severity::kInfo, EventKind::kControllerRegistered, ErrorCode::kOk, id,
         "lockstep controller registered (" + std::to_string(barrier_.size()) + " in the barrier)",
         wall_now);
  return protocol::Reply{};
}

World::Answer World::UnregisterController(const std::string& id, double wall_now) {
  Require(id);
  if (!barrier_.Registered(id))
    throw CommandError(ErrorCode::kBadRequest, "id: '" + id + "' has no registered controller");
  LeaveBarrier(id, EventKind::kControllerUnregistered, "unregistered", wall_now);
  return protocol::Reply{};
}

// ---- Time ------------------------------------------------------------------------------------

void World::Tick(double dt, double wall_now) {
  const double t_to = sim_time_ + dt;
  for (const auto& instance : fleet_.instances()) {
    if (instance->ExpireCommand(wall_now))
      Emit(Severity::kWarning, EventKind::kCommandTimeout, ErrorCode::kOk, instance->id(),
           "no torque command within the command timeout: zero torque", wall_now);
    const bool advanced = instance->Advance(t_to);
    if (instance->TakeSaturation())
      Emit(Severity::kWarning, EventKind::kTorqueSaturated, ErrorCode::kOk, instance->id(),
           std::string("the ") + protocol::ToString(instance->mode()) +
               " controller asked for more than the torque limit " +
               models::FormatValue(instance->torque_limit()) +
               " N m: saturated (reported once per goal)",
           wall_now);
    if (!advanced) {
      Emit(Severity::kError, EventKind::kFault, ErrorCode::kFaulted, instance->id(),
           "integration failed at t = " + models::FormatValue(instance->time()) + ": " +
               instance->fault_reason(),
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

void World::LeaveBarrier(const std::string& id, EventKind kind, const std::string& why,
                         double wall_now) {
  if (!barrier_.Unregister(id)) return;
  Emit(kind == EventKind::kControllerDropped ? Severity::kWarning : Severity::kInfo, kind,
       ErrorCode::kOk, id,
       "lockstep controller left the barrier: " + why + " (" + std::to_string(barrier_.size()) +
           " left)",
       wall_now);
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
    if (Instance* instance = fleet_.Find(id))
      transport_.PublishState(instance->View(tick_));
    else
      LeaveBarrier(id, EventKind::kControllerUnregistered, "its instance is gone",
                   wall_now);  // never wait for it
  }
}

void World::RepublishCatalogue() {
  for (const auto& instance : fleet_.instances()) PublishEntry(*instance);
}

void World::RestartWatchdogs(double wall_now) {
  for (const auto& instance : fleet_.instances()) instance->RestartWatchdog(wall_now);
}

}  // namespace sleigh::server
