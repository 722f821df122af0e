// The origami Chaplygin sleigh: a bistable generalized Kresling segment carried by a sleigh,
// Ch. 8.2, geometry (8.14)-(8.15), dynamics of Sec. 8.2.3 ((8.16)-(8.17)), Figs. 8.11-8.13.
//
// Kresling geometry (Sec. 8.2.1). From n, p, mu_i, H (the text's phi is phi_k here):
//   phi_k = pi/n,  R = p / (2 sin phi_k),  gamma = pi/2 - phi_k,
//   d_i = 2 R cos(gamma - mu_i gamma),  b_i = sqrt(p^2 + d_i^2 - 2 p d_i cos(mu_i gamma)),
//   b_g = sqrt(b_i^2 + H^2),
//   l(alpha) = sqrt(H^2 + 2 R^2 (cos(alpha + 2 phi_k) - cos(alpha_c + 2 phi_k)))    (8.15)
//   b(alpha) = sqrt(2 R^2 (1 - cos alpha) + l(alpha)^2)                             (8.14)
//   alpha_c = 2 mu_i gamma (fully contracted, l = H),  alpha_e = min{alpha | b(alpha) = b_g}.
// (8.15) gives b^2 - b_g^2 = -4 R^2 sin(phi_k) (sin(alpha + phi_k) - sin(alpha_c + phi_k)) once
// b_i^2 = 2 R^2 (1 - cos alpha_c) (the traditional pattern closes flat at alpha_c), so the roots
// in (alpha_c - 2 pi, alpha_c] are alpha_c and alpha_e = pi - 2 phi_k - alpha_c = 2 (1 - mu_i)
// gamma, the fully extended state. We compute b_g from the printed d_i, b_i and alpha_e in that
// closed form; the tests check b(alpha_e) = b_g = b(alpha_c) and that no smaller root exists
// in [0, alpha_e). alpha_e < alpha_c needs mu_i > 1/2 (mu_i = 1/2 merges the wells; below it the
// "lower limit" alpha_e of the text would lie above its "upper limit" alpha_c).
// Strain and energy: eps = b / b_g - 1,  U = 1/2 K eps^2; normalized E = U / K = 1/2 eps^2, with
// E = 0 at both wells and a single maximum between them (Fig. 8.7).
//
// Sleigh (Sec. 8.2.3, Fig. 8.10 (a)). q = (x, y, theta, alpha): (x, y) the sleigh's vertical
// plate (mass m_c, inertia I1; the figures' m1), theta the heading of X_b, alpha the rotation of
// the segment's free face (mass m_k; the figures' m2). Interpretation of "a = 10": the plate is
// joined to the wheel P by a rigid arm of length a, P = (x, y) - a X_b. The segment's axis is
// Y_b; the free face is at
//   x_k = x - l(alpha) sin theta,  y_k = y + l(alpha) cos theta   (as printed).
// Constraint: P does not slip along Y_b,
//   W(q) q_dot = -sin theta x_dot + cos theta y_dot - a theta_dot = 0.
// The printed constraint and (8.16) omit -a theta_dot, i.e. they put P at the plate; with a
// listed as a parameter of every figure the arm has to enter, and this is where it enters.
// lambda is the lateral force on P along Y_b (force W^T lambda).
// Reduced velocities v = (u, omega1, omega2): u = x_dot cos theta + y_dot sin theta, the
// longitudinal velocity of P (the text's "velocity of P in the axis pointing to the centre of
// mass"; we take the body axis X_b, as in (2.6)), omega1 = theta_dot, omega2 = alpha_dot:
//   x_dot = u cos theta - a omega1 sin theta,  y_dot = u sin theta + a omega1 cos theta.
// Kinetic energy:
//   T = 1/2 m_c |v_plate|^2 + 1/2 m_k |v_k|^2 + 1/2 (I1 + I3) theta_dot^2 + 1/2 I2 alpha_dot^2.
// The printed Lagrangian writes (I1 + I3 + m l^2) theta_dot^2 next to m_k's point-mass term; that
// counts m_k l^2 theta_dot^2 twice (|v_k|^2 already holds it), so m l^2 is dropped. The inertia
// placement follows the Lagrangian (I3 on theta_dot, I2 on alpha_dot); the prose says the face's
// inertia about z is I2 and about its own axis I3, the opposite. With I1 = I2 = I3 = 0.01 in every
// figure the two readings give the same equations.
// Dissipation: R = 1/2 c_u u^2 + 1/2 c_k l_dot^2, l_dot = l'(alpha) alpha_dot.
// Input: the torque tau on the free face about Y_b drives alpha: B = (0, 0, 0, 1). Its reaction
// on the plate is about the horizontal axis Y_b and does not enter the planar dynamics.
// The reduced equations (8.17) are in the missing appendix: the engine derives them from
// M, V = U(alpha), W, R, S (no closed form).
//
// Fig. 8.11 (A = 100, Omega = 1, at rest from alpha_e or alpha_c). The text does not say sin or
// cos; the limit cycles are the same for both (only the transient differs). Period means on the
// limit cycle, this model vs the text (Sec. 8.2.4):
//   from alpha_e: u_bar = 1.982e-2, omega1_bar = 1.549e-2   text 1.75e-2, 1.47e-2 (+13 %, +5 %)
//   from alpha_c: u_bar = 6.008e-3, omega1_bar = 9.030e-3   text 4.15e-3, 7.94e-3 (+45 %, +14 %)
// and omega2_bar = 0. The qualitative claims hold: u_bar, omega1_bar > 0 (circles), both larger
// in the extended well, the circle u_bar / omega1_bar larger there (1.28 vs 0.67), a brief
// backward transient. The transient is slow: from alpha_c u_bar stays < 0 for ~900 s and the
// limit cycle settles after ~6000 s. The text's pairs are one-period means on this transient:
// `sleigh-analyze sweep` over the start of the measured period (client/analyze/figures/ch8.py,
// gallery/ch8.md) matches both components at one time, from alpha_e over [1379.5, 1385.8] s
// (1.7521e-2, 1.4681e-2; 0.13 %) and from alpha_c over [1872.0, 1878.3] s (4.1574e-3, 7.9265e-3;
// 0.18 %), as an independent derivation of Ch. 8 had suggested. So the model reproduces the
// text's numbers on its transient and predicts the settled means above; not tuned. (Fig. 8.13
// shows 300 s per well; the text does not say when its means were taken.) Other readings we
// tried and rejected: P at the plate
// (a absent, the printed (8.16)) or (x, y) = P with the plate at P + a X_b and the face at
// P + l Y_b: the face then moves along the line through P and the sleigh does not move at all;
// adding the double-counted m_k l^2 (approximated through I3) moves alpha_c further away
// (u_bar = 1.02e-2).
//
// Units: the text's figures mix mm (Fig. 8.7) and m (a = 10 m); the model is scale-free in the
// sense that every length is in one unit, taken as [m]. K [J] (eps is dimensionless), masses [kg],
// inertias [kg m^2], c_u [N s/m], c_k [N s/m] (on l_dot), tau [N m].
// Defaults are Figs. 8.11-8.13: n = 8, p = 7, H = 5, mu_i = 0.8, K = 5e4, c_k = 1,
// m_c = m_k = 0.5, I1 = I2 = I3 = 0.01, a = 10, c_u = 0.1. Default initial state: at rest in the
// contracted well, alpha = alpha_c (Figs. 8.12, 8.13).
//
// Validation: all finite; n an integer >= 3 (stored as a double); p > 0; 1/2 < mu_i < 1 (see
// above; mu_i >= 1 puts alpha_e <= 0); H > 0 (H = 0 is the flat-foldable traditional pattern:
// l(alpha_c) = 0 and l'(alpha) diverges at the contracted well); K > 0; m_c, m_k > 0;
// I1, I2, I3, a, c_u, c_k >= 0. On [alpha_e, alpha_c] l decreases from l(alpha_e) to H > 0.
// At run time alpha may leave that range; where l^2 <= 0 the derivative is NaN, which
// Derivatives reports (false) and the integrator treats as a recoverable error, never an abort.
#pragma once

#include <cmath>
#include <optional>

#include "sleigh/models/planar_body.h"
#include "sleigh/models/system_model.h"

namespace sleigh::models {

struct KreslingParams {
  double n = 8.0;     // [1] sides of the base and top polygons (integer >= 3)
  double p = 7.0;     // [m] polygon side length
  double mu_i = 0.8;  // [1] angle ratio of the traditional pattern
  double H = 5.0;     // [m] segment length at the fully contracted state
  double K = 5e4;     // [J] material stiffness, U = 1/2 K eps^2
  double c_k = 1.0;   // [N s/m] damping of the segment on l_dot
  double m_c = 0.5;   // [kg] sleigh plate (the figures' m1)
  double m_k = 0.5;   // [kg] free face of the segment (the figures' m2)
  double I1 = 0.01;   // [kg m^2] plate about z
  double I2 = 0.01;   // [kg m^2] free face, on alpha_dot (see header)
  double I3 = 0.01;   // [kg m^2] free face, on theta_dot (see header)
  double a = 10.0;    // [m] arm from the plate (x, y) back to the wheel P
  double c_u = 0.1;   // [N s/m] longitudinal friction at P
};

namespace kresling {

// Constants of the pattern (Sec. 8.2.1); pure function of n, p, mu_i, H.
struct Geometry {
  double phi_k;    // [rad] pi / n
  double R;        // [m] circumradius of the polygons
  double gamma;    // [rad] pi/2 - phi_k
  double d_i;      // [m] valley crease, traditional pattern
  double b_i;      // [m] mountain crease, traditional pattern
  double b_g;      // [m] mountain crease, generalized pattern (strain-free length)
  double alpha_c;  // [rad] fully contracted well, 2 mu_i gamma
  double alpha_e;  // [rad] fully extended well, 2 (1 - mu_i) gamma
};
Geometry MakeGeometry(const KreslingParams& p);

// l(alpha)^2 of (8.15); the segment exists where it is > 0.
template <class T>
T LengthSquared(const KreslingParams& p, const Geometry& g, const T& alpha) {
  using std::cos;
  return p.H * p.H +
         2.0 * g.R * g.R * (cos(alpha + 2.0 * g.phi_k) - cos(g.alpha_c + 2.0 * g.phi_k));
}
// l(alpha) of (8.15): distance between the polygons; NaN where l^2 < 0.
template <class T>
T Length(const KreslingParams& p, const Geometry& g, const T& alpha) {
  using std::sqrt;
  return sqrt(LengthSquared(p, g, alpha));
}
// l'(alpha) = -R^2 sin(alpha + 2 phi_k) / l(alpha).
template <class T>
T LengthSlope(const KreslingParams& p, const Geometry& g, const T& alpha) {
  using std::sin;
  return -g.R * g.R * sin(alpha + 2.0 * g.phi_k) / Length(p, g, alpha);
}
// b(alpha) of (8.14): mountain crease length.
template <class T>
T Crease(const KreslingParams& p, const Geometry& g, const T& alpha) {
  using std::cos;
  using std::sqrt;
  return sqrt(2.0 * g.R * g.R * (1.0 - cos(alpha)) + LengthSquared(p, g, alpha));
}
// eps = b / b_g - 1.
template <class T>
T Strain(const KreslingParams& p, const Geometry& g, const T& alpha) {
  return Crease(p, g, alpha) / g.b_g - 1.0;
}
// Normalized strain energy E = 1/2 eps^2 (Fig. 8.7); U = K E.
inline double NormalizedEnergy(const KreslingParams& p, const Geometry& g, double alpha) {
  const double e = Strain(p, g, alpha);
  return 0.5 * e * e;
}

}  // namespace kresling

struct KreslingSystem {
  using Params = KreslingParams;
  static constexpr int kNq = 4;
  static constexpr int kNv = 3;
  static constexpr bool kHasClosedForm = false;

  static const ParamTable<Params>& Table();
  static const ModelInfo& Info();
  static void Validate(const Params& p);

  template <class T>
  static Mat<T, 4, 4> MassMatrix(const Params& p, const Vec<T, 4>& q) {
    const kresling::Geometry g = kresling::MakeGeometry(p);
    // The plate at the body origin; the face at l(alpha) Y_b.
    const Vec<T, 2> b(T(0.0), kresling::Length(p, g, q(3)));
    const Vec<T, 2> db(T(0.0), kresling::LengthSlope(p, g, q(3)));
    const Mat<T, 2, 4> J = PointMassJacobian(q(2), b, db);
    Mat<T, 4, 4> M = T(p.m_k) * (J.transpose() * J);  // T(): see compliant.h
    M(0, 0) += p.m_c;
    M(1, 1) += p.m_c;
    M(2, 2) += p.I1 + p.I3;
    M(3, 3) += p.I2;
    return M;
  }
  template <class T>
  static T Potential(const Params& p, const Vec<T, 4>& q) {
    const T e = kresling::Strain(p, kresling::MakeGeometry(p), q(3));
    return 0.5 * p.K * e * e;
  }
  template <class T>
  static Mat<T, 1, 4> Constraint(const Params& p, const Vec<T, 4>& q) {
    return WheelConstraint(q, p.a);  // P = (x, y) - a X_b
  }
  template <class T>
  static Mat<T, 4, 3> KinematicMap(const Params& p, const Vec<T, 4>& q) {
    Mat<T, 4, 3> S = WheelKinematicMap(q, p.a);
    S(3, 2) = T(1.0);  // alpha_dot = omega2
    return S;
  }
  template <class T>
  static T Rayleigh(const Params& p, const Vec<T, 4>& q, const Vec<T, 4>& q_dot) {
    const T u = ForwardSpeed(q, q_dot);
    const T l_dot = kresling::LengthSlope(p, kresling::MakeGeometry(p), q(3)) * q_dot(3);
    return 0.5 * p.c_u * u * u + 0.5 * p.c_k * l_dot * l_dot;
  }
  static Vec<double, 4> InputMap(const Params&, const Vec<double, 4>&) {
    return Vec<double, 4>(0.0, 0.0, 0.0, 1.0);
  }

  // At rest in the contracted well alpha_c (Figs. 8.12, 8.13).
  static Vec<double, 7> DefaultInitialState(const Params& p);

  // For ShapeWells: alpha (x[3]) and its rate omega2 (x[6]); lower = alpha_e, upper = alpha_c.
  static std::optional<Wells> ShapeWells(const Params& p);
};

// Instantiated once, in kresling.cc (the AutoDiff Jacobian is heavy to compile).
extern template class SystemModel<KreslingSystem>;

}  // namespace sleigh::models
