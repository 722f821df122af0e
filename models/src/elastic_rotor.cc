#include "sleigh/models/elastic_rotor.h"

#include "factories.h"
#include "rotor_body.h"

namespace sleigh::models {

const ParamTable<ElasticRotorParams>& ElasticRotorSystem::Table() {
  using P = ElasticRotorParams;
  static const ParamTable<P> table{
      {"m_c", "kg", "mass of the sleigh body", &P::m_c},
      {"I_c", "kg m^2", "moment of inertia of the body about its centre C", &P::I_c},
      {"m_r", "kg", "mass of the rotor", &P::m_r},
      {"I_r", "kg m^2", "moment of inertia of the rotor about its own centre of mass", &P::I_r},
      {"a", "m", "distance from the hinge C to the rotor's centre of mass", &P::a},
      {"b", "m", "distance from the contact point P forward to C", &P::b},
      {"k1", "N m/rad^2", "spring V = k1 delta^2 + k2 delta^4: quadratic coefficient", &P::k1},
      {"k2", "N m/rad^4", "spring V = k1 delta^2 + k2 delta^4: quartic coefficient (>= 0)", &P::k2},
      {"c_u", "N s/m", "longitudinal viscous friction (R = 1/2 c_u u^2)", &P::c_u},
      {"c_omega", "N m s/rad", "rotational damping of the body (R = 1/2 c_omega omega1^2)",
       &P::c_omega},
      {"c_delta", "N m s/rad", "damping of the joint (R = 1/2 c_delta omega2^2)", &P::c_delta},
  };
  return table;
}

const ParamTable<ElasticRotorScaledParams>& ElasticRotorSystem::ScaledTable() {
  using S = ElasticRotorScaledParams;
  static const ParamTable<S> table{
      {"eps", "1", "m_c/m = b/(a + b) (6.7)", &S::eps},
      {"K", "1", "inertia factor: I_c = K m_c b^2, I_r = K m_r a^2 (6.7)", &S::K},
      {"m", "kg", "total mass m_c + m_r", &S::m},
      {"l", "m", "a + b: distance from P to the rotor's centre of mass at delta = 0", &S::l},
  };
  return table;
}

const ModelInfo& ElasticRotorSystem::Info() {
  static const ModelInfo info = [] {
    ModelInfo i = MakeInfo<ElasticRotorSystem>(
        "elastic_rotor",
        "Chaplygin sleigh with a rotor on a Duffing spring joint: fixed points, Hopf bifurcations "
        "and limit cycles instead of chaos; optional joint torque and dissipation",
        "Ch. 6, (6.1)-(6.2), scaling (6.7)", PoseCoordinates("the centre C (hinge of the rotor)"),
        {{"u", "m/s", false, "longitudinal velocity of the body axis X_b"},
         {"omega1", "rad/s", false, "angular velocity of the sleigh theta_dot"},
         {"omega2", "rad/s", false, "rate of the joint angle delta_dot"}},
        "joint torque between body and rotor, on delta [N m]");
    i.q.push_back({"delta", "rad", false, "rotor angle relative to X_b, counter-clockwise"});
    i.scaled_params = ScaledTable().Specs();
    i.scaled_note =
        "m_c = eps m, m_r = (1 - eps) m, b = eps l, a = (1 - eps) l, I_c = K m_c b^2, "
        "I_r = K m_r a^2; k1, k2, c_u, c_omega, c_delta are shared; do not mix with m_c, I_c, "
        "m_r, I_r, a, b";
    return i;
  }();
  return info;
}

void ElasticRotorSystem::Validate(const Params& p) {
  RequireAllFinite(Table(), p);
  internal::ValidateRotorBody(p.m_c, p.I_c, p.m_r, p.I_r, p.a, p.b);
  RequireNonNegative("k2", p.k2);
  RequireNonNegative("c_u", p.c_u);
  RequireNonNegative("c_omega", p.c_omega);
  RequireNonNegative("c_delta", p.c_delta);
}

void ElasticRotorSystem::ValidateScaled(const ScaledParams& s) {
  RequireAllFinite(ScaledTable(), s);
  if (!(s.eps > 0.0 && s.eps < 1.0))
    throw ParameterError("eps",
                         "must be in (0, 1) (eps = 0, 1 are singular), got " + FormatValue(s.eps));
  RequireNonNegative("K", s.K);
  RequirePositive("m", s.m);
  RequirePositive("l", s.l);
}

ElasticRotorParams ElasticRotorSystem::FromScaled(const ScaledParams& s) {
  Params p;
  p.m_c = s.eps * s.m;
  p.m_r = (1.0 - s.eps) * s.m;
  p.b = s.eps * s.l;
  p.a = (1.0 - s.eps) * s.l;
  p.I_c = s.K * p.m_c * p.b * p.b;
  p.I_r = s.K * p.m_r * p.a * p.a;
  return p;
}

bool ElasticRotorSystem::ReplacedByScaled(const std::string& name) {
  for (const char* n : {"m_c", "I_c", "m_r", "I_r", "a", "b"})
    if (name == n) return true;
  return false;
}

template class SystemModel<ElasticRotorSystem>;

}  // namespace sleigh::models
