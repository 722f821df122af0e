// Instance::Record and Instance::Restore: an instance as plain data and back (checkpoint.h says
// what is kept and what a restore starts again).
#include <cmath>
#include <string>
#include <utility>

#include "sleigh/server/instance.h"

namespace sleigh::server {
namespace {

void RequireState(const std::string& field, const std::vector<double>& x, size_t nx) {
  if (x.size() != nx)
    throw CommandError(ErrorCode::kInvalidState, field + ": has " + std::to_string(x.size()) +
                                                     " entries, the model has " +
                                                     std::to_string(nx));
  for (size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw CommandError(ErrorCode::kInvalidState,
                         field + "[" + std::to_string(i) + "]: must be finite");
}

}  // namespace

InstanceRecord Instance::Record() const {
  InstanceRecord r;
  r.id = id_;
  r.model = model_id_;
  r.params = params_;
  r.torque_limit = torque_limit_;
  r.command_timeout = command_timeout_;
  r.integrator = integrator_options_;
  r.spawned_at = spawned_at_;
  r.x0 = x0_;
  r.t = integrator_->time();
  r.x.assign(integrator_->state(), integrator_->state() + model_->nx());
  r.mode = mode_;
  r.held_torque = held_torque_;
  r.torque_source = torque_source_;
  r.goal = goal_;
  r.plan_t0 = plan_t0_;
  r.restarted_at = restarted_at_;
  r.status = status_;
  r.fault_reason = fault_reason_;
  return r;
}

std::unique_ptr<Instance> Instance::Restore(const InstanceRecord& r, double wall_now) {
  // The constructor validates model, parameters, limits and tolerances as a spawn does.
  InstanceSpec spec;
  spec.model = r.model;
  spec.params = r.params;
  spec.torque_limit = r.torque_limit;
  spec.command_timeout = r.command_timeout;
  InstanceDefaults defaults;
  defaults.integrator = r.integrator;
  auto instance = std::make_unique<Instance>(r.id, spec, defaults, r.spawned_at, wall_now);
  Instance& in = *instance;
  const size_t nx = static_cast<size_t>(in.model_->nx());
  RequireState("x0", r.x0, nx);
  RequireState("x", r.x, nx);
  if (!std::isfinite(r.t) || r.t < r.spawned_at)
    throw CommandError(ErrorCode::kInvalidState, "t: must be finite and >= spawned_at");
  in.x0_ = r.x0;
  in.integrator_->Reset(r.t, r.x);
  // The goal: the same plan request again, then the same reset restart (checkpoint.h).
  if (!std::holds_alternative<control::NoGoal>(r.goal)) {
    Plan plan = MakePlan(in.RequestFor(r.goal, r.plan_t0));
    in.ApplyGoal(r.goal, std::move(plan));
    if (r.restarted_at) {
      in.controller_ = in.controller_->Restart(*r.restarted_at);
      in.restarted_at_ = r.restarted_at;
    }
  }
  if (r.mode == ControlMode::kExternal) {
    if (!std::holds_alternative<control::NoGoal>(r.goal))
      throw CommandError(ErrorCode::kBadRequest, "mode: external with a goal");
    if (!std::isfinite(r.held_torque) || std::abs(r.held_torque) > in.torque_limit_)
      throw CommandError(ErrorCode::kTorqueLimit,
                         "held_torque: must be finite and within the torque limit");
    in.mode_ = ControlMode::kExternal;
    in.torque_source_ = r.torque_source;
    // A topic writer's liveliness does not survive the restart: zero until it writes again.
    in.held_torque_ = r.torque_source == TorqueSource::kTopic ? 0.0 : r.held_torque;
  } else if (r.mode != in.mode_) {
    throw CommandError(ErrorCode::kBadRequest, std::string("mode: ") + protocol::ToString(r.mode) +
                                                   " does not match the goal " +
                                                   control::GoalKind(r.goal));
  }
  if (r.status == InstanceStatus::kFault) {
    in.status_ = InstanceStatus::kFault;
    in.fault_reason_ = r.fault_reason;
  }
  return instance;
}

}  // namespace sleigh::server
