#include "sleigh/models/chaplygin.h"

#include "factories.h"

namespace sleigh::models {

const ParamTable<ChaplyginParams>& ChaplyginSystem::Table() {
  static const ParamTable<ChaplyginParams> table{
      {"m", "kg", "mass", &ChaplyginParams::m},
      {"J", "kg m^2", "moment of inertia about the centre of mass", &ChaplyginParams::J},
      {"b", "m", "distance from the contact point P forward to the centre of mass",
       &ChaplyginParams::b},
  };
  return table;
}

const ModelInfo& ChaplyginSystem::Info() {
  static const ModelInfo info = MakeInfo<ChaplyginSystem>(
      "chaplygin", "classical Chaplygin sleigh: energy conserving, omega -> 0, u -> const > 0",
      "Example 2.0.1, (2.10)-(2.15)", PoseCoordinates("the centre of mass"),
      {{"u", "m/s", false, "longitudinal velocity of the body axis"},
       {"omega", "rad/s", false, "angular velocity theta_dot"}},
      "");
  return info;
}

void ChaplyginSystem::Validate(const Params& p) {
  RequireAllFinite(Table(), p);
  RequirePositive("m", p.m);
  RequireNonNegative("J", p.J);
  RequireNonNegative("b", p.b);
  if (!(p.J + p.m * p.b * p.b > 0.0)) throw ParameterError("J", "J + m b^2 must be > 0");
}

template class SystemModel<ChaplyginSystem>;

}  // namespace sleigh::models
