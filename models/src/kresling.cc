#include "sleigh/models/kresling.h"

#include "factories.h"

namespace sleigh::models {
namespace kresling {

Geometry MakeGeometry(const KreslingParams& p) {
  Geometry g;
  g.phi_k = M_PI / p.n;
  g.R = p.p / (2.0 * std::sin(g.phi_k));
  g.gamma = 0.5 * M_PI - g.phi_k;
  g.d_i = 2.0 * g.R * std::cos(g.gamma - p.mu_i * g.gamma);
  g.b_i = std::sqrt(p.p * p.p + g.d_i * g.d_i - 2.0 * p.p * g.d_i * std::cos(p.mu_i * g.gamma));
  g.b_g = std::sqrt(g.b_i * g.b_i + p.H * p.H);
  g.alpha_c = 2.0 * p.mu_i * g.gamma;
  g.alpha_e = 2.0 * (1.0 - p.mu_i) * g.gamma;  // = pi - 2 phi_k - alpha_c, see the header
  return g;
}

}  // namespace kresling

const ParamTable<KreslingParams>& KreslingSystem::Table() {
  using P = KreslingParams;
  static const ParamTable<P> table{
      {"n", "1", "number of polygon sides n (integer >= 3)", &P::n},
      {"p", "m", "polygon side length p", &P::p},
      {"mu_i", "1", "angle ratio mu_i of the traditional pattern (1/2 < mu_i < 1)", &P::mu_i},
      {"H", "m", "segment length H at the fully contracted state", &P::H},
      {"K", "J", "material stiffness K, U = 1/2 K eps^2", &P::K},
      {"c_k", "N s/m", "damping c_k of the segment on the length rate l_dot", &P::c_k},
      {"m_c", "kg", "sleigh plate mass m_c (the figures' m1)", &P::m_c},
      {"m_k", "kg", "free face mass m_k (the figures' m2)", &P::m_k},
      {"I1", "kg m^2", "plate moment of inertia I1 about z", &P::I1},
      {"I2", "kg m^2", "free face inertia I2, on alpha_dot", &P::I2},
      {"I3", "kg m^2", "free face inertia I3, on theta_dot", &P::I3},
      {"a", "m", "arm a from the plate back to the wheel P", &P::a},
      {"c_u", "N s/m", "longitudinal friction c_u at the wheel P", &P::c_u},
  };
  return table;
}

const ModelInfo& KreslingSystem::Info() {
  static const ModelInfo info = MakeInfo<KreslingSystem>(
      "kresling",
      "origami sleigh: a bistable generalized Kresling segment across the sleigh, driven by a "
      "torque on its free face; circles of different speed and radius in each well",
      "Ch. 8.2, (8.14)-(8.17)",
      [] {
        auto q = PoseCoordinates("the sleigh plate (mass m_c)");
        q.push_back({"alpha", "rad", false,
                     "rotation of the segment's free face; alpha_e extended, alpha_c contracted"});
        return q;
      }(),
      {{"u", "m/s", false, "longitudinal velocity of the wheel P"},
       {"omega1", "rad/s", false, "angular velocity theta_dot"},
       {"omega2", "rad/s", false, "segment rotation rate alpha_dot"}},
      "torque on the segment's free face about Y_b [N m]",
      [] {
        // Speed goals by shooting. Well goals: K_p = K_d = 400 by default, Fig. 8.12's gains (the
        // torque drives alpha directly; alpha_c -> alpha_e in under 5 s, 2.67 s measured in
        // well_switch_test).
        ControlFacts control;
        control.well_gains = PdGains{400.0, 400.0};
        return control;
      }());
  return info;
}

void KreslingSystem::Validate(const Params& p) {
  RequireAllFinite(Table(), p);
  if (!(p.n >= 3.0) || std::floor(p.n) != p.n)
    throw ParameterError("n", "must be an integer >= 3, got " + FormatValue(p.n));
  RequirePositive("p", p.p);
  if (!(p.mu_i > 0.0 && p.mu_i < 1.0))
    throw ParameterError("mu_i", "must be in (0, 1), got " + FormatValue(p.mu_i));
  RequireNonNegative("H", p.H);
  const kresling::Geometry g = kresling::MakeGeometry(p);
  if (!(g.alpha_e < g.alpha_c))
    throw ParameterError("mu_i", "must be > 1/2 (got " + FormatValue(p.mu_i) +
                                     "): the extended well alpha_e = 2 (1 - mu_i) gamma = " +
                                     FormatValue(g.alpha_e) +
                                     " must lie below the contracted "
                                     "well alpha_c = 2 mu_i gamma = " +
                                     FormatValue(g.alpha_c));
  // l decreases on [alpha_e, alpha_c] (alpha + 2 phi_k stays in (0, pi) for mu_i < 1), so its
  // smallest value there is l(alpha_c) = H.
  if (!(kresling::LengthSquared(p, g, g.alpha_c) > 0.0 &&
        kresling::LengthSquared(p, g, g.alpha_e) > 0.0))
    throw ParameterError("H", "must be > 0 (got " + FormatValue(p.H) +
                                  "): the segment length l(alpha_c) = H vanishes and l'(alpha) "
                                  "diverges at the contracted well (flat-foldable pattern)");
  RequirePositive("K", p.K);
  RequireNonNegative("c_k", p.c_k);
  RequirePositive("m_c", p.m_c);
  RequirePositive("m_k", p.m_k);
  RequireNonNegative("I1", p.I1);
  RequireNonNegative("I2", p.I2);
  RequireNonNegative("I3", p.I3);
  RequireNonNegative("a", p.a);
  RequireNonNegative("c_u", p.c_u);
}

Vec<double, 7> KreslingSystem::DefaultInitialState(const Params& p) {
  Vec<double, 7> x0 = Vec<double, 7>::Zero();
  x0(3) = kresling::MakeGeometry(p).alpha_c;
  return x0;
}

std::optional<Wells> KreslingSystem::ShapeWells(const Params& p) {
  const kresling::Geometry g = kresling::MakeGeometry(p);
  return Wells{kNq - 1, kNq + kNv - 1, g.alpha_e, g.alpha_c};
}

template class SystemModel<KreslingSystem>;

}  // namespace sleigh::models
