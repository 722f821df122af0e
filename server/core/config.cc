#include "sleigh/server/config.h"

#include <cmath>

#include "sleigh/control/controller.h"
#include "sleigh/models/limits.h"
#include "sleigh/models/model.h"
#include "sleigh/server/types.h"

namespace sleigh::server {

using models::ParameterError;

void Validate(const ServerConfig& c) {
  if (c.name.size() > 31)
    throw ParameterError("name", "must be at most 31 characters (empty: sleighd picks one)");
  if (const std::string error = models::RateError(c.rate_hz, c.rtf); !error.empty()) {
    const size_t colon = error.find(": ");
    throw ParameterError(error.substr(0, colon), error.substr(colon + 2));
  }
  models::RequireNonNegative("lockstep_timeout", c.lockstep_timeout);
  if (!(c.checkpoint_period >= 0.01 && c.checkpoint_period <= 1.0))
    throw ParameterError("checkpoint_period",
                         "must be in [0.01, 1] s, got " + models::FormatValue(c.checkpoint_period));
  if (c.time_mode == protocol::TimeMode::kKeep ||
      c.time_mode == protocol::TimeMode::kAsFastAsPossible)
    throw ParameterError(
        "time_mode",
        "must be realtime, lockstep or synchronous (as_fast_as_possible is its own flag)");
  if (c.as_fast_as_possible && c.time_mode != protocol::TimeMode::kRealtime)
    throw ParameterError("as_fast_as_possible", "cannot be combined with a lockstep time_mode");
  if (c.state_decimation < 1) throw ParameterError("state_decimation", "must be >= 1");
  if (c.status_decimation < 1) throw ParameterError("status_decimation", "must be >= 1");
  if (c.capacity < 1) throw ParameterError("capacity", "must be >= 1");
  if (static_cast<int>(c.fleet.size()) > c.capacity)
    throw ParameterError("fleet", "has more instances than capacity");
  models::RequireWithin("defaults.torque_limit", models::kTorqueLimit, c.defaults.torque_limit);
  models::RequireWithin("defaults.command_timeout", models::kCommandTimeout,
                        c.defaults.command_timeout);
  models::RequireWithin("defaults.rtol", models::kRtol, c.defaults.integrator.rtol);
  models::RequireWithin("defaults.atol", models::kAtol, c.defaults.integrator.atol);
  models::RequireWithin("defaults.max_steps", models::kMaxSteps,
                        static_cast<double>(c.defaults.integrator.max_steps_per_call));
  try {
    sim::Validate(c.defaults.integrator);
  } catch (const ParameterError& e) {
    throw ParameterError("defaults." + e.name(), Reason(e));
  }
  if (c.domain < 0 || c.domain > 230) throw ParameterError("domain", "must be in 0..230");
}

namespace {

bool InCatalogue(const std::string& id) {
  for (const auto& info : models::Catalogue())
    if (info.id == id) return true;
  return false;
}

// `goal` if this build can plan it for the model, else Fig. 3.1's periodic input.
control::Goal GoalOrPeriodic(const InstanceSpec& spec, control::Goal goal,
                             std::vector<std::string>* notes) {
  try {
    const auto model = models::MakeModel(spec.model, spec.params);
    control::MakeController(*model, goal, 0.0);
    return goal;
  } catch (const std::exception& e) {
    if (notes != nullptr)
      notes->push_back(spec.id + ": " + control::GoalKind(goal) + " goal unavailable (" + e.what() +
                       "); using periodic A=2, Omega=1 instead");
    control::PeriodicGoal periodic;
    periodic.torque.A = 2.0;
    periodic.torque.Omega = 1.0;
    return periodic;
  }
}

}  // namespace

ServerConfig DefaultConfig(std::vector<std::string>* notes) {
  ServerConfig config;

  InstanceSpec cruiser;
  cruiser.id = "cruiser";
  cruiser.model = "viscous";
  control::SpeedHeadingGoal speed;
  speed.speed = 0.3;
  cruiser.goal = GoalOrPeriodic(cruiser, speed, notes);
  config.fleet.push_back(cruiser);

  InstanceSpec circler;
  circler.id = "circler";
  circler.model = "viscous";
  circler.params = {{"m", 1.0}, {"I", 1.0}, {"b", 1.0}, {"c", 1.0}};  // Fig. 4.2
  circler.init = {{"x", 10.0}, {"theta", 1.5707963267948966}};  // on the circle, heading along it
  control::PathGoal path;
  path.path = control::CirclePath{0.0, 0.0, 10.0, false};
  path.lookahead = 1.5;
  circler.goal = GoalOrPeriodic(circler, path, notes);
  config.fleet.push_back(circler);

  InstanceSpec tumbler;
  tumbler.id = "tumbler";
  if (InCatalogue("passive_rotor")) {
    tumbler.model = "passive_rotor";
  } else {
    tumbler.model = "chaplygin";
    tumbler.init = {{"u", 0.5}, {"omega", 1.0}};
    if (notes != nullptr)
      notes->push_back("tumbler: passive_rotor not in this build; using chaplygin");
  }
  config.fleet.push_back(tumbler);
  return config;
}

}  // namespace sleigh::server
