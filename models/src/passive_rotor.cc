#include "sleigh/models/passive_rotor.h"

#include "factories.h"
#include "rotor_body.h"

namespace sleigh::models {

const ParamTable<PassiveRotorParams>& PassiveRotorSystem::Table() {
  static const ParamTable<PassiveRotorParams> table{
      {"m_c", "kg", "mass of the sleigh body", &PassiveRotorParams::m_c},
      {"I_c", "kg m^2", "moment of inertia of the body about its centre C",
       &PassiveRotorParams::I_c},
      {"m_r", "kg", "mass of the rotor", &PassiveRotorParams::m_r},
      {"I_r", "kg m^2", "moment of inertia of the rotor about its own centre of mass",
       &PassiveRotorParams::I_r},
      {"a", "m", "distance from the hinge C to the rotor's centre of mass", &PassiveRotorParams::a},
      {"b", "m", "distance from the contact point P forward to C", &PassiveRotorParams::b},
  };
  return table;
}

const ParamTable<PassiveRotorScaledParams>& PassiveRotorSystem::ScaledTable() {
  static const ParamTable<PassiveRotorScaledParams> table{
      {"eps", "1", "small parameter eps = m_r/m = a/b (5.4)", &PassiveRotorScaledParams::eps},
      {"K", "1", "K^2 = 1 + I_c/(m b^2); sets I_r = (K^2 - 1 + eps) m_r a^2 (header)",
       &PassiveRotorScaledParams::K},
      {"m", "kg", "total mass m_c + m_r", &PassiveRotorScaledParams::m},
      {"b", "m", "distance from the contact point P forward to C", &PassiveRotorScaledParams::b},
  };
  return table;
}

const ModelInfo& PassiveRotorSystem::Info() {
  static const ModelInfo info = [] {
    ModelInfo i = MakeInfo<PassiveRotorSystem>(
        "passive_rotor",
        "Chaplygin sleigh with a passive unbalanced rotor hinged at its centre: unactuated, energy "
        "conserving, chaotic",
        "Ch. 5, (5.1)-(5.8) (right-hand side re-derived from (5.1))",
        PoseCoordinates("the centre C (hinge of the rotor)"),
        {{"u", "m/s", false, "longitudinal velocity of the body axis X_b"},
         {"Omega", "rad/s", false, "angular velocity of the sleigh theta_dot"},
         {"omega", "rad/s", false, "absolute angular velocity of the rotor beta_dot"}},
        "");
    i.q.push_back({"delta", "rad", true, "theta - beta: rotor angle, clockwise from X_b"});
    i.scaled_params = ScaledTable().Specs();
    i.scaled_note =
        "m_r = eps m, m_c = (1 - eps) m, a = eps b, I_c = (K^2 - 1) m b^2, "
        "I_r = (K^2 - 1 + eps) m_r a^2; do not mix with m_c, I_c, m_r, I_r, a";
    return i;
  }();
  return info;
}

void PassiveRotorSystem::Validate(const Params& p) {
  RequireAllFinite(Table(), p);
  internal::ValidateRotorBody(p.m_c, p.I_c, p.m_r, p.I_r, p.a, p.b);
}

void PassiveRotorSystem::ValidateScaled(const ScaledParams& s) {
  RequireAllFinite(ScaledTable(), s);
  RequirePositive("m", s.m);
  RequirePositive("b", s.b);
  if (!(s.eps > 0.0 && s.eps < 1.0))
    throw ParameterError("eps", "must be in (0, 1) (m_r = eps m < m), got " + FormatValue(s.eps));
  if (!(s.K >= 1.0))
    throw ParameterError("K", "must be >= 1 (I_c = (K^2 - 1) m b^2 >= 0), got " + FormatValue(s.K));
}

PassiveRotorParams PassiveRotorSystem::FromScaled(const ScaledParams& s) {
  Params p;
  const double k2m1 = s.K * s.K - 1.0;
  p.m_r = s.eps * s.m;
  p.m_c = (1.0 - s.eps) * s.m;
  p.a = s.eps * s.b;
  p.b = s.b;
  p.I_c = k2m1 * s.m * s.b * s.b;
  p.I_r = (k2m1 + s.eps) * p.m_r * p.a * p.a;
  return p;
}

bool PassiveRotorSystem::ReplacedByScaled(const std::string&) { return true; }

template class SystemModel<PassiveRotorSystem>;

}  // namespace sleigh::models
