// Internal: the sleigh-with-a-rotor body shared by passive_rotor (Ch. 5) and elastic_rotor
// (Ch. 6): a sleigh (m_c, I_c about its centre C), a rotor hinged at C (m_r, I_r about its own
// centre of mass, at distance a from C), the runner at distance b behind C.
#pragma once

#include "sleigh/models/params.h"

namespace sleigh::models::internal {

// Throws ParameterError unless the masses, inertias and lengths are >= 0 and the locked inertia
// ((5.3), (6.2)) is positive definite for every rotor angle: m > 0, I_c + m b^2 > 0 and
// I_r + m_r m_c a^2 / m > 0 (Schur complement at the worst angle, sin^2 = 1).
inline void ValidateRotorBody(double m_c, double I_c, double m_r, double I_r, double a, double b) {
  RequireNonNegative("m_c", m_c);
  RequireNonNegative("I_c", I_c);
  RequireNonNegative("m_r", m_r);
  RequireNonNegative("I_r", I_r);
  RequireNonNegative("a", a);
  RequireNonNegative("b", b);
  const double m = m_c + m_r;
  if (!(m > 0.0)) throw ParameterError("m_c", "total mass m_c + m_r must be > 0");
  if (!(I_c + m * b * b > 0.0))
    throw ParameterError("I_c", "I_c + m b^2 must be > 0 (the sleigh needs rotational inertia)");
  if (!(I_r + m_r * m_c * a * a / m > 0.0))
    throw ParameterError("I_r", "I_r + m_r m_c a^2 / m must be > 0 (the rotor needs inertia)");
}

}  // namespace sleigh::models::internal
