#include "world.h"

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
  template <class Other>
  std::string operator()(const Other&) const { return ""; }
};

}  // namespace

World::World(const ServerConfig& config, Transport& transport) : config_(config), transport_(transport) {}

void World::SpawnFleet(double wall_now) {
  for (size_t i = 0; i < config_.fleet.size(); ++i) {
    try {
      Spawn(config_.fleet[i], wall_now);
    } catch (const CommandError& e) {
      throw CommandError(e.code(), "fleet[" + std::to_string(i) + "]." + e.what());
    }
  }
}

void World::Emit(Severity severity, EventKind kind, ErrorCode code, const std::string& id,
                 const std::string& text, double wall_now) {
  EventRecord e;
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

void World::Reply(const RequestOrigin& origin, ReplyData reply) {
  reply.tick = tick_;
  reply.sim_time = sim_time_;
  transport_.Reply(origin, reply);
}

void World::Reject(const std::optional<RequestOrigin>& origin, const std::string& id, const Result& result,
                   double wall_now) {
  Emit(Severity::kWarning, EventKind::kCommandRejected, result.code, id,
       std::string(protocol::ToString(result.code)) + ": " + result.message, wall_now);
  if (origin) {
    ReplyData reply;
    reply.result = result;
    Reply(*origin, std::move(reply));
  }
}

Instance& World::Require(const std::string& id) {
  Instance* instance = fleet_.Find(id);
  if (instance == nullptr) throw CommandError(ErrorCode::kUnknownInstance, "id: no instance '" + id + "'");
  return *instance;
}

void World::Publish(Instance& instance) {
  transport_.PublishInstance(instance.Snapshot());
  transport_.PublishState(instance.View(tick_));
}

ReplyData World::Spawn(const InstanceSpec& spec, double wall_now) {
  if (static_cast<int>(fleet_.size()) >= config_.capacity)
    throw CommandError(ErrorCode::kCapacity,
                       "the fleet is full (capacity " + std::to_string(config_.capacity) + ")");
  const std::string id = spec.id.empty() ? fleet_.FreeId(spec.model) : spec.id;
  ValidateId(id);
  if (fleet_.Find(id) != nullptr) throw CommandError(ErrorCode::kDuplicateId, "id: '" + id + "' is already in the fleet");
  Instance& instance = fleet_.Add(std::make_unique<Instance>(id, spec, config_.defaults, sim_time_, wall_now));
  Publish(instance);
  Emit(Severity::kInfo, EventKind::kSpawned, ErrorCode::kOk, id,
       spec.model + " (" + Describe(spec.params) + "), mode " + protocol::ToString(instance.mode()), wall_now);
  ReplyData reply;
  reply.id = id;
  return reply;
}

void World::Handle(const Envelope& envelope, double wall_now) {
  ReplyData reply;
  try {
    const Command& command = envelope.command;
    if (const auto* c = std::get_if<SpawnCommand>(&command)) {
      reply = Spawn(c->spec, wall_now);
    } else if (const auto* c = std::get_if<KillCommand>(&command)) {
      Require(c->id);
      fleet_.Remove(c->id);
      transport_.RemoveInstance(c->id);
      Emit(Severity::kInfo, EventKind::kKilled, ErrorCode::kOk, c->id, "killed", wall_now);
    } else if (const auto* c = std::get_if<ResetCommand>(&command)) {
      Instance& instance = Require(c->id);
      instance.Reset(c->init, sim_time_);
      Publish(instance);
      Emit(Severity::kInfo, EventKind::kReset, ErrorCode::kOk, c->id, "reset (" + Describe(c->init) + ")", wall_now);
    } else if (const auto* c = std::get_if<SetParamsCommand>(&command)) {
      Instance& instance = Require(c->id);
      instance.SetParams(c->params, sim_time_);
      Publish(instance);
      Emit(Severity::kInfo, EventKind::kParamsChanged, ErrorCode::kOk, c->id, Describe(c->params), wall_now);
    } else if (std::holds_alternative<ListCommand>(command)) {
      reply.ids = fleet_.Ids();
    } else if (const auto* c = std::get_if<TorqueCommand>(&command)) {
      Instance& instance = Require(c->id);
      const ControlMode before = instance.mode();
      if (instance.CommandTorque(c->tau, c->source, wall_now))
        Emit(Severity::kInfo, EventKind::kGoalCancelled, ErrorCode::kOk, c->id,
             std::string("torque command took over from the ") + protocol::ToString(before) + " controller",
             wall_now);
      if (before != instance.mode()) transport_.PublishInstance(instance.Snapshot());
    } else if (const auto* c = std::get_if<GoalCommand>(&command)) {
      Instance& instance = Require(c->id);
      instance.SetGoal(c->goal, sim_time_);
      transport_.PublishInstance(instance.Snapshot());
      if (instance.has_controller()) transport_.PublishControllerStatus(c->id, sim_time_, instance.ControllerStatus());
      Emit(Severity::kInfo, EventKind::kGoalSet, ErrorCode::kOk, c->id, control::GoalKind(c->goal), wall_now);
    } else if (const auto* c = std::get_if<TorqueWriterLost>(&command)) {
      Instance* instance = fleet_.Find(c->id);
      if (instance != nullptr && instance->LoseTorqueWriter())
        Emit(Severity::kWarning, EventKind::kTorqueWriterLost, ErrorCode::kOk, c->id,
             "torque writer lost (liveliness lapsed or writer gone): zero torque", wall_now);
    } else if (const auto* c = std::get_if<InvalidCommand>(&command)) {
      throw CommandError(c->code, c->message);
    } else {
      throw CommandError(ErrorCode::kBadRequest, "world control is not a fleet command");
    }
  } catch (const CommandError& e) {
    Reject(envelope.origin, std::visit(TargetOf{}, envelope.command), Result{e.code(), e.what()}, wall_now);
    return;
  } catch (const std::exception& e) {
    Reject(envelope.origin, std::visit(TargetOf{}, envelope.command),
           Result{ErrorCode::kInternal, std::string("unexpected: ") + e.what()}, wall_now);
    return;
  }
  if (envelope.origin) Reply(*envelope.origin, std::move(reply));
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
      transport_.PublishInstance(instance->Snapshot());
      transport_.PublishState(instance->View(tick_ + 1));  // once, with status FAULT
    }
  }
  sim_time_ = t_to;
  ++tick_;
  const bool states = tick_ % static_cast<uint64_t>(config_.state_decimation) == 0;
  const bool statuses = tick_ % static_cast<uint64_t>(config_.status_decimation) == 0;
  for (const auto& instance : fleet_.instances()) {
    if (instance->status() == InstanceStatus::kFault) continue;
    if (states) transport_.PublishState(instance->View(tick_));
    if (statuses && instance->has_controller())
      transport_.PublishControllerStatus(instance->id(), sim_time_, instance->ControllerStatus());
  }
}

void World::RestartWatchdogs(double wall_now) {
  for (const auto& instance : fleet_.instances()) instance->RestartWatchdog(wall_now);
}

}  // namespace sleigh::server
