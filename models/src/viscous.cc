#include "sleigh/models/viscous.h"

#include "factories.h"

namespace sleigh::models {

const ParamTable<ViscousParams>& ViscousSystem::Table() {
  static const ParamTable<ViscousParams> table{
      {"m", "kg", "mass", &ViscousParams::m},
      {"I", "kg m^2", "moment of inertia about the centre of mass", &ViscousParams::I},
      {"b", "m", "distance from the contact point P forward to the centre of mass",
       &ViscousParams::b},
      {"c", "N s/m", "viscous friction coefficient at P along the runner", &ViscousParams::c},
  };
  return table;
}

const ModelInfo& ViscousSystem::Info() {
  static const ModelInfo info = MakeInfo<ViscousSystem>(
      "viscous",
      "viscous Chaplygin sleigh driven by an internal rotor torque: periodic torque gives a "
      "figure-eight limit cycle and a serpentine path",
      "(3.1)-(3.2), (4.1)-(4.3)", PoseCoordinates("the centre of mass"),
      {{"u", "m/s", false, "longitudinal velocity of the body axis"},
       {"omega", "rad/s", false, "angular velocity theta_dot"}},
      "rotor reaction torque on the body [N m]", [] {
        // Chapter 3-4's harmonic balance plans speed, heading and path goals on these equations.
        ControlFacts control;
        control.speed = SpeedPlan::kHarmonicBalance;
        control.path_goals = true;
        return control;
      }());
  return info;
}

void ViscousSystem::Validate(const Params& p) {
  RequireAllFinite(Table(), p);
  RequirePositive("m", p.m);
  RequireNonNegative("I", p.I);
  RequireNonNegative("b", p.b);
  RequireNonNegative("c", p.c);
  if (!(p.I + p.m * p.b * p.b > 0.0)) throw ParameterError("I", "I + m b^2 must be > 0");
}

template class SystemModel<ViscousSystem>;

}  // namespace sleigh::models
