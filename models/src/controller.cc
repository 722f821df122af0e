// Goal validation and the controller factory.
#include "sleigh/control/controller.h"

#include <cmath>

#include "sleigh/control/path_follower.h"
#include "sleigh/control/shooting.h"
#include "sleigh/control/speed_heading.h"
#include "sleigh/control/well_switch.h"
#include "sleigh/models/limits.h"
#include "sleigh/models/viscous.h"

namespace sleigh::control {
namespace {

using models::ParameterError;
using models::RequireFinite;
using models::RequirePositive;

using models::RequireMagnitude;
using models::RequireWithin;

// A periodic torque within the catalogue's ranges (models/limits.h): Omega = 1e300 asked CVODE
// for more steps than any tick can take.
void ValidateRanges(const PeriodicTorque& p, const std::string& prefix) {
  RequireWithin(prefix + "Omega", models::kGoalOmega, p.Omega);
  RequireWithin(prefix + "A", models::kGoalTorque, p.A);
  RequireWithin(prefix + "tau0", models::kGoalTorque, p.tau0);
  RequireMagnitude(prefix + "phi", p.phi);
}

void ValidatePath(const Path& path) {
  if (const auto* line = std::get_if<LinePath>(&path)) {
    RequireMagnitude("path.x0", line->x0);
    RequireMagnitude("path.y0", line->y0);
    RequireMagnitude("path.direction", line->direction);
  } else if (const auto* circle = std::get_if<CirclePath>(&path)) {
    RequireMagnitude("path.cx", circle->cx);
    RequireMagnitude("path.cy", circle->cy);
    RequirePositive("path.radius", circle->radius);
    RequireMagnitude("path.radius", circle->radius);
  } else {
    const auto& points = std::get<WaypointPath>(path).points;
    if (points.size() < 2)
      throw ParameterError("path.points", "a waypoint path needs at least 2 points");
    for (size_t i = 0; i < points.size(); ++i) {
      const std::string name = "path.points[" + std::to_string(i) + "]";
      RequireMagnitude(name, points[i][0]);
      RequireMagnitude(name, points[i][1]);
      if (i > 0 && points[i] == points[i - 1])
        throw ParameterError(name, "repeats the previous point (zero-length segment)");
    }
  }
}

// The open-loop controller: tau = tau0 + A sin|cos(Omega t + phi), or zero.
class OpenLoopController final : public Controller {
 public:
  OpenLoopController(std::string kind, PeriodicTorque torque)
      : kind_(std::move(kind)), torque_(torque) {}
  double Torque(double t, const double*) const override { return torque_(t); }
  bool Update(double, const double*) override { return false; }
  ControllerStatus Status() const override {
    ControllerStatus s;
    s.kind = kind_;
    s.method = "open_loop";
    s.solved = true;
    s.converged = true;
    s.A = torque_.A;
    s.Omega = torque_.Omega;
    s.tau0 = torque_.tau0;
    return s;
  }
  // No state and no phase of its own: the torque is a function of t alone.
  std::unique_ptr<Controller> Restart(double) const override {
    return std::make_unique<OpenLoopController>(kind_, torque_);
  }

 private:
  std::string kind_;
  PeriodicTorque torque_;
};

// The viscous sleigh's parameters of a model whose speed goals are planned by harmonic balance
// (ModelInfo::control).
models::ViscousParams ViscousParamsOf(const models::Model& model) {
  return models::ViscousSystem::Table().Apply(model.Params());
}

// "compliant, kresling": the catalogue's models with default well gains, for messages.
std::string BistableModels() {
  std::string ids;
  for (const auto& info : models::Catalogue())
    if (info.control.well_gains) ids += (ids.empty() ? "" : ", ") + info.id;
  return ids;
}

}  // namespace

// Each field's sign rule, then its range in the catalogue (models/limits.h).
void Validate(const Goal& goal) {
  if (const auto* g = std::get_if<PeriodicGoal>(&goal)) {
    control::Validate(g->torque);
    ValidateRanges(g->torque, "");
  } else if (const auto* g = std::get_if<SpeedHeadingGoal>(&goal)) {
    RequirePositive("speed", g->speed);
    RequireWithin("speed", models::kGoalSpeed, g->speed);
    if (IsSet(g->heading)) RequireMagnitude("heading", g->heading);
    RequirePositive("Omega", g->Omega);
    RequireWithin("Omega", models::kGoalOmega, g->Omega);
    if (IsSet(g->gain)) RequireMagnitude("gain", g->gain);
  } else if (const auto* g = std::get_if<PathGoal>(&goal)) {
    ValidatePath(g->path);
    RequirePositive("speed", g->speed);
    RequireWithin("speed", models::kGoalSpeed, g->speed);
    RequirePositive("lookahead", g->lookahead);
    RequireMagnitude("lookahead", g->lookahead);
    RequirePositive("Omega", g->Omega);
    RequireWithin("Omega", models::kGoalOmega, g->Omega);
    RequireMagnitude("gain", g->gain);
  } else if (const auto* g = std::get_if<WellGoal>(&goal)) {
    if (g->well != 0 && g->well != 1) throw ParameterError("well", "must be 0 or 1");
    if (IsSet(g->Kp)) RequirePositive("Kp", g->Kp), RequireMagnitude("Kp", g->Kp);
    if (IsSet(g->Kd)) models::RequireNonNegative("Kd", g->Kd), RequireMagnitude("Kd", g->Kd);
    RequirePositive("tolerance", g->tolerance);
    RequireMagnitude("tolerance", g->tolerance);
    if (IsSet(g->rate_tolerance))
      RequirePositive("rate_tolerance", g->rate_tolerance),
          RequireMagnitude("rate_tolerance", g->rate_tolerance);
    control::Validate(g->resume);
    ValidateRanges(g->resume, "resume.");
  }
}

std::unique_ptr<Controller> MakeController(const models::Model& model, const Goal& goal, double t0,
                                           const ControllerOptions& options) {
  Validate(goal);
  const std::string kind = GoalKind(goal);
  if (std::holds_alternative<NoGoal>(goal))
    return std::make_unique<OpenLoopController>(kind, PeriodicTorque{});
  if (!model.actuated())
    throw ParameterError("goal", "model '" + model.info().id + "' has no actuator");
  if (const auto* g = std::get_if<PeriodicGoal>(&goal))
    return std::make_unique<OpenLoopController>(kind, g->torque);
  const std::string& id = model.info().id;
  const models::ControlFacts& facts = model.info().control;
  if (const auto* g = std::get_if<SpeedHeadingGoal>(&goal)) {
    if (facts.speed == models::SpeedPlan::kHarmonicBalance) {
      OuterLoop loop;
      loop.enabled = options.outer_loop;
      return std::make_unique<SpeedHeadingController>(ViscousParamsOf(model), *g, t0, loop);
    }
    return std::make_unique<ShootingSpeedController>(model, *g, t0);
  }
  if (const auto* g = std::get_if<PathGoal>(&goal); g != nullptr && facts.path_goals) {
    PathFollowerOptions follower;
    follower.plan = options.dissertation_plan ? PlanKind::kDissertation : PlanKind::kImproved;
    follower.loop.enabled = options.outer_loop;
    return std::make_unique<PathFollower>(ViscousParamsOf(model), *g, t0, follower);
  }
  if (const auto* g = std::get_if<WellGoal>(&goal)) {
    const auto wells = models::ShapeWells(model);
    if (!wells)
      throw ParameterError("goal", "well goals need a bistable model (" + BistableModels() +
                                       "); '" + id + "' is not");
    WellGoal with_gains = *g;
    if (!facts.well_gains && !(IsSet(g->Kp) && IsSet(g->Kd)))
      throw ParameterError("Kp", "model '" + id + "' has no default well gains; give Kp and Kd");
    if (!IsSet(with_gains.Kp)) with_gains.Kp = facts.well_gains->Kp;
    if (!IsSet(with_gains.Kd)) with_gains.Kd = facts.well_gains->Kd;
    return std::make_unique<WellSwitchController>(*wells, with_gains, t0);
  }
  if (std::holds_alternative<PathGoal>(goal))
    throw ParameterError("goal",
                         "path goals are available for the viscous sleigh only (vector pursuit on "
                         "Chapter 4's harmonic balance); '" +
                             id + "' takes speed goals");
  throw ParameterError("goal",
                       kind + " goals are not available for model '" + model.info().id + "' yet");
}

}  // namespace sleigh::control
