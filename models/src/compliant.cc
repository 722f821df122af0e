#include "sleigh/models/compliant.h"

#include "factories.h"

namespace sleigh::models {
namespace compliant {

double PotentialSlope(const CompliantParams& p, double phi) {
  // d phi*/d phi = l1 cos(phi) / (l2 cos phi*) = l1 cos(phi) / B0(phi).
  return 2.0 * p.k1 * (2.0 * phi - M_PI) +
         4.0 * p.k2 * PhiStar(p, phi) * p.l1 * std::cos(phi) / B0(p, phi);
}

double CentreOfMass(const CompliantParams& p, double phi) {
  const double c = std::cos(phi);
  return ((B0(p, phi) - p.l1 * c) * p.m2 - 2.0 * p.l1 * c * p.m3) / (p.m1 + p.m2 + 2.0 * p.m3);
}

double CriticalRatio(const CompliantParams& p) {
  return p.l1 * std::asin(p.l1 / p.l2) / std::sqrt(p.l2 * p.l2 - p.l1 * p.l1);
}

bool Bistable(const CompliantParams& p) { return p.k1 / p.k2 < CriticalRatio(p); }

namespace {

// The minimum of V on (lo, hi) with the lowest V among the sign changes - -> + of dV/dphi on a
// uniform grid, refined by bisection until the bracket stops shrinking. Empty if none.
std::optional<double> LowestMinimum(const CompliantParams& p, double lo, double hi) {
  constexpr int kGrid = 2048;
  std::optional<double> best;
  double best_v = 0.0;
  double a = lo, fa = PotentialSlope(p, a);
  for (int k = 1; k <= kGrid; ++k) {
    const double b = lo + (hi - lo) * k / kGrid;
    const double fb = PotentialSlope(p, b);
    if (fa < 0.0 && fb > 0.0) {
      double l = a, r = b;
      for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (l + r);
        if (!(mid > l && mid < r)) break;
        if (PotentialSlope(p, mid) < 0.0) {
          l = mid;
        } else {
          r = mid;
        }
      }
      const double root = 0.5 * (l + r);
      const double v = Potential(p, root);
      if (!best || v < best_v) {
        best = root;
        best_v = v;
      }
    }
    a = b;
    fa = fb;
  }
  return best;
}

}  // namespace

std::optional<Minima> Wells(const CompliantParams& p) {
  if (!Bistable(p)) return std::nullopt;
  // Open intervals on either side of the maximum at pi/2; the end points are excluded (dV/dphi
  // vanishes at pi/2 itself, and phi in (0, pi) is the mechanism's range).
  constexpr double kEdge = 1e-9;
  const auto phi1 = LowestMinimum(p, kEdge, 0.5 * M_PI - kEdge);
  const auto phi2 = LowestMinimum(p, 0.5 * M_PI + kEdge, M_PI - kEdge);
  if (!phi1 || !phi2) return std::nullopt;
  return Minima{*phi1, *phi2};
}

}  // namespace compliant

const ParamTable<CompliantParams>& CompliantSystem::Table() {
  using P = CompliantParams;
  static const ParamTable<P> table{
      {"l1", "m", "short link length l1 (P to m3, m4)", &P::l1},
      {"l2", "m", "long link length l2 (m3, m4 to m2)", &P::l2},
      {"k1", "N m/rad", "torsional stiffness k1 of the joint at P", &P::k1},
      {"k2", "N m/rad", "torsional stiffness k2 of the joint at m2", &P::k2},
      {"m1", "kg", "node mass m1 at the wheel P", &P::m1},
      {"m2", "kg", "node mass m2 on the body axis", &P::m2},
      {"m3", "kg", "node mass m3 = m4 of each side node (balanced case)", &P::m3},
      {"c1", "N s/m", "friction c1 on the longitudinal velocity of P", &P::c1},
      {"c2", "N s/m", "friction c2 on the velocity of m2", &P::c2},
      {"c3", "N s/m", "friction c3 on the velocity of m3", &P::c3},
      {"c4", "N s/m", "friction c4 on the velocity of m4", &P::c4},
      {"c_m", "N m s/rad", "structural damping c_m on phi_dot", &P::c_m},
  };
  return table;
}

const ModelInfo& CompliantSystem::Info() {
  static const ModelInfo info = MakeInfo<CompliantSystem>(
      "compliant",
      "bistable compliant sleigh (pseudo-rigid-body model): the centre of mass moves with the "
      "shape phi between a closed and an open well, driven by a balanced rotor at the wheel",
      "Ch. 8.1, (8.1)-(8.13)",
      [] {
        auto q = PoseCoordinates("the wheel P (node m1)");
        q.push_back({"phi", "rad", false,
                     "PRBM angle of a short link from -X_b; pi/2 undeflected, < pi/2 closed"});
        return q;
      }(),
      {{"u", "m/s", false, "longitudinal velocity of the wheel P"},
       {"omega1", "rad/s", false, "angular velocity theta_dot"},
       {"omega2", "rad/s", false, "shape rate phi_dot"}},
      "balanced rotor reaction torque on the body [N m]",
      [] {
        // Speed goals by shooting. Well goals: K_p = 2, K_d = 0.5 by default. Not the text's
        // (it shows the law on the Kresling sleigh only): the torque acts on the body and
        // reaches phi only through the coupling, and Fig. 8.12's 400 peaks at thousands of N m
        // here and rings; these settle in ~20 s (the switch completes at 17.7 s from the closed
        // well, well_switch_test).
        ControlFacts control;
        control.well_gains = PdGains{2.0, 0.5};
        return control;
      }());
  return info;
}

void CompliantSystem::Validate(const Params& p) {
  RequireAllFinite(Table(), p);
  RequirePositive("l1", p.l1);
  RequirePositive("l2", p.l2);
  if (!(p.l2 > p.l1))
    throw ParameterError("l2", "must be > l1 = " + FormatValue(p.l1) + " (got " +
                                   FormatValue(p.l2) +
                                   "): the long links must span the short "
                                   "ones at phi = pi/2");
  RequirePositive("k1", p.k1);
  RequirePositive("k2", p.k2);
  RequirePositive("m1", p.m1);
  RequireNonNegative("m2", p.m2);
  RequirePositive("m3", p.m3);
  RequireNonNegative("c1", p.c1);
  RequireNonNegative("c2", p.c2);
  RequireNonNegative("c3", p.c3);
  RequireNonNegative("c4", p.c4);
  RequireNonNegative("c_m", p.c_m);
}

Vec<double, 7> CompliantSystem::DefaultInitialState(const Params& p) {
  Vec<double, 7> x0 = Vec<double, 7>::Zero();
  const auto wells = compliant::Wells(p);
  x0(3) = wells ? wells->phi1 : 0.5 * M_PI;
  return x0;
}

std::optional<Wells> CompliantSystem::ShapeWells(const Params& p) {
  const auto minima = compliant::Wells(p);
  if (!minima) return std::nullopt;
  return Wells{kNq - 1, kNq + kNv - 1, minima->phi1, minima->phi2};
}

template class SystemModel<CompliantSystem>;

}  // namespace sleigh::models
