#include "sleigh/models/two_link.h"

#include "factories.h"

namespace sleigh::models {

const ParamTable<TwoLinkParams>& TwoLinkSystem::Table() {
  using P = TwoLinkParams;
  static const ParamTable<P> table{
      {"eps", "1", "size of the tail link (length 2 eps, mass eps); the head is the rest", &P::eps},
      {"gamma", "1", "shape factor I = gamma m (length^2 + width^2); 1/12 for a uniform plate",
       &P::gamma},
      {"K", "M L^2/s^2", "joint spring, V = 1/2 K delta^2", &P::K},
      {"c_u", "M/s", "longitudinal viscous friction (R = 1/2 c_u u^2)", &P::c_u},
      {"c_omega", "M L^2/s", "rotational damping of the tail link (R = 1/2 c_omega omega1^2)",
       &P::c_omega},
      {"c_delta", "M L^2/s", "damping of the joint (R = 1/2 c_delta omega2^2)", &P::c_delta},
      {"hinge", "1",
       "hinge distance from P in units of eps: 2 (same mass distribution as one_link at delta = "
       "0), "
       "3 (the printed Ch. 7 equations)",
       &P::hinge},
  };
  return table;
}

const ModelInfo& TwoLinkSystem::Info() {
  static const ModelInfo info = [] {
    ModelInfo i = MakeInfo<TwoLinkSystem>(
        "two_link",
        "two-link Chaplygin sleigh (nondimensional): tail with the runner, head on a passive "
        "elastic joint driven by a joint torque",
        "Ch. 7 (hinge at 2 eps from P; hinge=3 the printed equations, see header)",
        PoseCoordinates("the contact point P"),
        {{"u", "L/s", false, "velocity of P along the tail axis X_b"},
         {"omega1", "rad/s", false, "angular velocity of the tail link theta_dot"},
         {"omega2", "rad/s", false, "rate of the joint angle delta_dot"}},
        "joint torque between tail and head, on delta [M L^2/s^2]");
    for (int k = 0; k < 2; ++k) i.q[k].unit = "L";
    i.q.push_back({"delta", "rad", false, "head angle relative to the tail, counter-clockwise"});
    return i;
  }();
  return info;
}

void TwoLinkSystem::Validate(const Params& p) {
  RequireAllFinite(Table(), p);
  if (!(p.eps > 0.0 && p.eps < 1.0))
    throw ParameterError("eps",
                         "must be in (0, 1) (both links need a length), got " + FormatValue(p.eps));
  RequireNonNegative("gamma", p.gamma);
  RequireNonNegative("K", p.K);
  RequireNonNegative("c_u", p.c_u);
  RequireNonNegative("c_omega", p.c_omega);
  RequireNonNegative("c_delta", p.c_delta);
  RequirePositive("hinge", p.hinge);
}

template class SystemModel<TwoLinkSystem>;

}  // namespace sleigh::models
