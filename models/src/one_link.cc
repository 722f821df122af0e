#include "sleigh/models/one_link.h"

#include "factories.h"

namespace sleigh::models {

const ParamTable<OneLinkParams>& OneLinkSystem::Table() {
  using P = OneLinkParams;
  static const ParamTable<P> table{
      {"gamma", "1",
       "shape factor, I = gamma (2^2 + 1^2) about the centre of mass; 1/12 for a "
       "uniform plate",
       &P::gamma},
      {"c_u", "M/s", "longitudinal viscous friction (R = 1/2 c_u u^2)", &P::c_u},
      {"c_omega", "M L^2/s", "rotational damping (R = 1/2 c_omega omega^2)", &P::c_omega},
  };
  return table;
}

const ModelInfo& OneLinkSystem::Info() {
  static const ModelInfo info = [] {
    ModelInfo i = MakeInfo<OneLinkSystem>(
        "one_link",
        "one-link Chaplygin sleigh of Ch. 7 (nondimensional rectangle 2 x 1, runner at the rear), "
        "the reference for two_link",
        "Ch. 7 (one-link comparison)", PoseCoordinates("the contact point P"),
        {{"u", "L/s", false, "velocity of P along the body axis X_b"},
         {"omega", "rad/s", false, "angular velocity theta_dot"}},
        "torque on the body [M L^2/s^2]");
    for (int k = 0; k < 2; ++k) i.q[k].unit = "L";
    return i;
  }();
  return info;
}

void OneLinkSystem::Validate(const Params& p) {
  RequireAllFinite(Table(), p);
  RequireNonNegative("gamma", p.gamma);
  RequireNonNegative("c_u", p.c_u);
  RequireNonNegative("c_omega", p.c_omega);
}

template class SystemModel<OneLinkSystem>;

}  // namespace sleigh::models
