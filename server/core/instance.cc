#include "sleigh/server/instance.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include "sleigh/models/limits.h"

namespace sleigh::server {
namespace {

using models::ParameterError;

void RequireKnownModel(const std::string& id) {
  std::string known;
  for (const auto& info : models::Catalogue()) {
    if (info.id == id) return;
    known += (known.empty() ? "" : ", ") + info.id;
  }
  throw CommandError(ErrorCode::kUnknownModel,
                     "model: unknown model '" + id + "'; known models are " + known);
}

bool Named(const std::vector<models::ParamSpec>& specs, const std::string& name) {
  for (const auto& spec : specs)
    if (spec.name == name) return true;
  return false;
}

// SetParams merges into the current (physical) parameter set, so a name of the scaled set only
// cannot be merged: it would be "combined" with every physical value already there. Rejected
// with what set does take.
void RequirePhysicalNames(const models::ModelInfo& info, const models::ParamMap& params) {
  std::string scaled_only, physical;
  for (const auto& spec : info.scaled_params)
    if (!Named(info.params, spec.name))
      scaled_only += (scaled_only.empty() ? "" : ", ") + spec.name;
  for (const auto& spec : info.params) physical += (physical.empty() ? "" : ", ") + spec.name;
  for (const auto& [name, value] : params)
    if (Named(info.scaled_params, name) && !Named(info.params, name))
      throw CommandError(ErrorCode::kInvalidParameter,
                         "params." + name + ": scaled parameters (" + scaled_only +
                             ") are accepted at spawn only; set takes the physical names " +
                             physical);
}

// `value` with as few digits as tell it apart from `other` (6, up to 17): "|100| N m exceeds the
// limit 100 N m" for 100.00000000000001 said nothing.
std::string FormatApart(double value, double other) {
  char a[40], b[40];
  for (int digits = 6; digits < 17; ++digits) {
    std::snprintf(a, sizeof a, "%.*g", digits, value);
    std::snprintf(b, sizeof b, "%.*g", digits, other);
    if (std::string(a) != b) return a;
  }
  std::snprintf(a, sizeof a, "%.17g", value);
  return a;
}

}  // namespace

Instance::Instance(std::string id, const InstanceSpec& spec, const InstanceDefaults& defaults,
                   double t0, double wall_now)
    : id_(std::move(id)), model_id_(spec.model) {
  RequireKnownModel(spec.model);
  try {
    model_ = models::MakeModel(spec.model, spec.params);
  } catch (const ParameterError& e) {
    throw FieldError(ErrorCode::kInvalidParameter, "params.", e);
  }
  params_ = model_->Params();
  torque_limit_ = spec.torque_limit.value_or(defaults.torque_limit);
  command_timeout_ = spec.command_timeout.value_or(defaults.command_timeout);
  integrator_options_ = defaults.integrator;
  if (spec.rtol) integrator_options_.rtol = *spec.rtol;
  if (spec.atol) integrator_options_.atol = *spec.atol;
  if (spec.max_steps) integrator_options_.max_steps_per_call = *spec.max_steps;
  try {
    // The catalogue's ranges (models/limits.h): torque_limit 1e308 was accepted, and a torque of
    // 1e300 under it faulted the instance.
    models::RequireWithin("torque_limit", models::kTorqueLimit, torque_limit_);
    models::RequireWithin("command_timeout", models::kCommandTimeout, command_timeout_);
    models::RequireWithin("rtol", models::kRtol, integrator_options_.rtol);
    models::RequireWithin("atol", models::kAtol, integrator_options_.atol);
    models::RequireWithin("max_steps", models::kMaxSteps,
                          static_cast<double>(integrator_options_.max_steps_per_call));
    sim::Validate(integrator_options_);
  } catch (const ParameterError& e) {
    throw FieldError(ErrorCode::kInvalidParameter, "", e);
  }
  try {
    x0_ = models::InitialState(*model_, spec.init);
  } catch (const ParameterError& e) {
    throw FieldError(ErrorCode::kInvalidState, "init.", e);
  }
  integrator_ = std::make_unique<sim::Integrator>(*model_, integrator_options_);
  xdot_.resize(model_->nx());
  StartAt(t0, wall_now);
}

Instance::~Instance() = default;

void Instance::StartAt(double t, double wall_now) {
  integrator_->Reset(t, x0_);
  spawned_at_ = t;
  last_command_wall_ = wall_now;
}

void Instance::RequireNotFaulted() const {
  if (status_ == InstanceStatus::kFault)
    throw CommandError(ErrorCode::kFaulted,
                       "instance is in FAULT (" + fault_reason_ + "); reset it first");
}

void Instance::InstallController(Plan plan) {
  // The old controller goes before the model it was built on.
  controller_.reset();
  controller_model_ = std::move(plan.model);
  controller_ = std::move(plan.controller);
  plan_t0_ = plan.t0;
  restarted_at_.reset();
  saturated_ = false;
  saturation_reported_ = false;
}

bool Instance::CommandTorque(double tau, TorqueSource source, double wall_now) {
  if (!std::isfinite(tau))
    throw CommandError(ErrorCode::kInvalidTorque,
                       "tau: must be finite, got " + models::FormatValue(tau));
  if (!model_->actuated())
    throw CommandError(ErrorCode::kNotActuated, "tau: model '" + model_id_ + "' has no actuator");
  if (std::abs(tau) > torque_limit_)
    throw CommandError(ErrorCode::kTorqueLimit, "tau: |" + FormatApart(tau, torque_limit_) +
                                                    "| N m exceeds the instance's limit " +
                                                    FormatApart(torque_limit_, tau) + " N m");
  RequireNotFaulted();
  const bool cancelled = controller_ != nullptr;
  InstallController(Plan{});
  goal_ = control::NoGoal{};
  if (mode_ != ControlMode::kExternal || tau != held_torque_) integrator_->MarkDiscontinuity();
  mode_ = ControlMode::kExternal;
  held_torque_ = tau;
  torque_source_ = source;
  last_command_wall_ = wall_now;
  expired_ = false;
  writer_lost_ = false;
  return cancelled;
}

PlanRequest Instance::RequestFor(const control::Goal& goal, double t) const {
  return RequestFor(goal, t, *model_);
}

PlanRequest Instance::RequestFor(const control::Goal& goal, double t,
                                 const models::Model& model) const {
  PlanRequest r;
  r.model = model_id_;
  r.params = model.Params();
  r.goal = goal;
  r.t0 = t;
  r.torque_limit = torque_limit_;
  return r;
}

void Instance::ApplyGoal(const control::Goal& goal, Plan plan) {
  InstallController(std::move(plan));
  goal_ = goal;
  mode_ = protocol::ModeOf(goal);
  held_torque_ = 0.0;
  integrator_->MarkDiscontinuity();
}

void Instance::SetGoal(const control::Goal& goal, double t) {
  const bool none = std::holds_alternative<control::NoGoal>(goal);
  ApplyGoal(goal, none ? Plan{} : MakePlan(RequestFor(goal, t)));
}

void Instance::Reset(const models::ParamMap& init, double t) {
  std::vector<double> x0;
  try {
    x0 = models::InitialState(*model_, init);
  } catch (const ParameterError& e) {
    throw FieldError(ErrorCode::kInvalidState, "init.", e);
  }
  // A shooting plan as planned, the cheap controllers made again at t (Controller::Restart). The
  // model they were planned on has the instance's parameters and stays.
  std::unique_ptr<control::Controller> restarted;
  try {
    if (controller_ != nullptr) restarted = controller_->Restart(t);
  } catch (const ParameterError& e) {
    throw FieldError(ErrorCode::kInvalidGoal, "goal.", e);
  }
  integrator_->Reset(t, x0);
  controller_ = std::move(restarted);
  if (controller_ != nullptr) restarted_at_ = t;
  saturated_ = false;
  saturation_reported_ = false;
  held_torque_ = 0.0;
  status_ = InstanceStatus::kRunning;
  fault_reason_.clear();
}

std::unique_ptr<models::Model> Instance::PrepareParams(const models::ParamMap& params) const {
  RequireNotFaulted();
  RequirePhysicalNames(model_->info(), params);
  models::ParamMap merged = params_;
  for (const auto& [name, value] : params) merged[name] = value;
  try {
    return models::MakeModel(model_id_, merged);  // an unknown name in `params` throws here
  } catch (const ParameterError& e) {
    throw FieldError(ErrorCode::kInvalidParameter, "params.", e);
  }
}

void Instance::ApplyParams(std::unique_ptr<models::Model> model, Plan plan, double t) {
  RequireNotFaulted();
  auto integrator = std::make_unique<sim::Integrator>(*model, integrator_options_);
  integrator->Reset(t, integrator_->state());
  // Old controller and integrator go before the model they refer to.
  InstallController(std::move(plan));
  integrator_ = std::move(integrator);
  model_ = std::move(model);
  params_ = model_->Params();
}

void Instance::SetParams(const models::ParamMap& params, double t) {
  auto model = PrepareParams(params);
  const bool none = std::holds_alternative<control::NoGoal>(goal_);
  Plan plan = none ? Plan{} : MakePlan(RequestFor(goal_, t, *model));
  ApplyParams(std::move(model), std::move(plan), t);
}

bool Instance::ExpireCommand(double wall_now) {
  if (mode_ != ControlMode::kExternal || command_timeout_ <= 0.0 || expired_) return false;
  if (wall_now - last_command_wall_ <= command_timeout_) return false;
  expired_ = true;
  if (held_torque_ != 0.0) integrator_->MarkDiscontinuity();
  held_torque_ = 0.0;
  return true;
}

bool Instance::LoseTorqueWriter() {
  if (mode_ != ControlMode::kExternal || torque_source_ != TorqueSource::kTopic || writer_lost_)
    return false;
  writer_lost_ = true;
  if (held_torque_ != 0.0) integrator_->MarkDiscontinuity();
  held_torque_ = 0.0;
  return true;
}

double Instance::TorqueAt(double t, const double* x) const {
  if (controller_ != nullptr) {
    // A closed-loop law (a PD well switch, a speed plan) can ask for more than the actuator
    // gives; the instance's limit applies to it as to external commands.
    const double tau = controller_->Torque(t, x);
    if (!(std::abs(tau) > torque_limit_)) return tau;  // NaN passes: the integrator reports it
    saturated_ = true;
    return std::copysign(torque_limit_, tau);
  }
  return mode_ == ControlMode::kExternal ? held_torque_ : 0.0;
}

bool Instance::TakeSaturation() {
  if (!saturated_ || saturation_reported_) return false;
  saturation_reported_ = true;
  return true;
}

bool Instance::Advance(double t_to) {
  if (status_ == InstanceStatus::kFault) return true;
  try {
    if (controller_ != nullptr && controller_->Update(integrator_->time(), integrator_->state()))
      integrator_->MarkDiscontinuity();
    auto torque = [this](double t, const double* x) { return TorqueAt(t, x); };
    const sim::AdvanceResult r = integrator_->AdvanceTo(t_to, torque);
    if (r.ok()) return true;
    fault_reason_ = r.reason;
  } catch (const std::exception& e) {
    fault_reason_ = e.what();
  }
  status_ = InstanceStatus::kFault;
  return false;
}

StateView Instance::View(uint64_t tick) {
  StateView v;
  v.id = &id_;
  v.seq = tick;
  v.t = integrator_->time();
  v.x = integrator_->state();
  v.nq = model_->nq();
  v.nv = model_->nv();
  v.tau = TorqueAt(v.t, v.x);
  model_->Derivatives(v.x, v.tau, xdot_.data(), &v.lambda);
  v.energy = model_->Energy(v.x);
  v.mode = mode_;
  v.status = status_;
  return v;
}

control::ControllerStatus Instance::ControllerStatus() const {
  return controller_ != nullptr ? controller_->Status() : control::ControllerStatus{};
}

protocol::InstanceInfo Instance::Snapshot() const {
  protocol::InstanceInfo s;
  s.id = id_;
  s.model = model_id_;
  s.mode = mode_;
  s.status = status_;
  s.status_reason = fault_reason_;
  s.params = params_;
  const auto& info = model_->info();
  for (size_t i = 3; i < info.q.size(); ++i) s.shape_names.push_back(info.q[i].name);
  for (const auto& c : info.v) s.velocity_names.push_back(c.name);
  s.actuated = model_->actuated();
  s.torque_limit = torque_limit_;
  s.command_timeout = command_timeout_;
  s.spawned_at = spawned_at_;
  s.goal = goal_;
  s.spawned_utc = spawned_utc_;
  return s;
}

}  // namespace sleigh::server
