// The compliant bistable Chaplygin sleigh: pseudo-rigid-body model (PRBM) of Ch. 8.1,
// (8.1)-(8.13), driven by a balanced rotor at the wheel.
//
// Geometry (Fig. 8.1 is missing from the text; this placement is ours, checked against (8.9)).
// Body frame X_b-Y_b with origin at the wheel P, X_b forward, heading theta. Point masses only:
// the text lumps every link's mass at the four nodes (Sec. 8.1.1), so there is no rotational
// inertia of its own anywhere.
//   m1 at P = (0, 0);
//   m3, m4 at (-l1 cos phi, +l1 sin phi) and (-l1 cos phi, -l1 sin phi)   (short links, length l1)
//   m2 on the axis at (B0(phi) - l1 cos phi, 0)                          (long links, length l2)
//   with phi* = asin(l1 sin(phi) / l2)                                   (8.2)
//   and  B0(phi) = l2 cos phi* = sqrt(l2^2 - l1^2 sin^2 phi).
// phi is the angle of a short link from -X_b; phi = pi/2 is the undeflected position (the two
// short links on one line), phi < pi/2 "closed", phi > pi/2 "open". The centre of mass lies on
// X_b at
//   l_c(phi) = ((B0 - l1 cos phi) m2 - 2 l1 cos phi m3) / (m1 + m2 + 2 m3)            (8.9)
// which this placement reproduces exactly (the test reads it back from M).
// m4 = m3: the text restricts itself to the balanced case (Sec. 8.1.1, "m4 = m3"), which is also
// what makes the two joints at the rotor act as one; only m3 is a parameter.
//
// Coordinates q = (x, y, theta, phi), (x, y) = P = the position of m1 (the text's (x1, y1)).
// Lagrangian (8.1): L = 1/2 q_dot^T M(q) q_dot - V(phi), M = sum_i m_i J_i^T J_i with J_i the
// Jacobian of mass i's world position (planar_body.h).
// Potential (8.2): V(phi) = 1/2 k1 (2 phi - pi)^2 + 2 k2 phi*^2.
// Bistability (8.3): V''(pi/2) = 4 k1 - 4 k2 l1 asin(l1/l2) / sqrt(l2^2 - l1^2), so V has two
// minima phi1 < pi/2 < phi2 (and a maximum at pi/2) iff
//   k1 / k2 < l1 asin(l1/l2) / sqrt(l2^2 - l1^2)  (= 0.30230 for l1 = 1, l2 = 2).
// The printed (8.3) carries a stray factor gamma on the right; we use the condition above (the
// direct calculation the text refers to). V is even about pi/2, so phi2 = pi - phi1.
// Constraint (8.4): W(q) = [-sin theta, cos theta, 0, 0] (P does not slip along Y_b); lambda is
// the lateral force on P along Y_b.
// Reduced velocities (2.6): v = (u, omega1, omega2), u = x_dot cos theta + y_dot sin theta the
// longitudinal velocity of P, omega1 = theta_dot, omega2 = phi_dot; kinematic map (2.7)
//   x_dot = u cos theta,  y_dot = u sin theta,  theta_dot = omega1,  phi_dot = omega2.
// Dissipation (Ch. 8.1, unnumbered):
//   R = 1/2 c1 u^2 + 1/2 sum_{i=2..4} c_i |v_i|^2 + 1/2 c_m phi_dot^2,
// v_i the inertial velocity of mass i (J_i q_dot). Since m1 sits at P its velocity is u X_b.
// Input: the balanced rotor at P exerts a torque tau on the body about z: B = (0, 0, 1, 0).
// The rotor is balanced and its spin is prescribed, so it adds no configuration or mass term
// of its own (as for the viscous sleigh); tau is its reaction torque.
// The reduced equations (8.6)-(8.8) and their coefficients A_1..A_4, B_0..B_7 are in the
// dissertation's missing appendix; the engine derives them from M, V, W, R, S (no closed form).
// Energy E = 1/2 q_dot^T M q_dot + V(phi) is conserved for c = 0, tau = 0. Without dissipation
// and forcing omega1 = 0 is invariant (Sec. 8.1.3): the mass distribution is symmetric about X_b.
//
// Units: lengths [m], masses [kg], k1, k2 [N m/rad], c1..c4 [N s/m], c_m [N m s/rad].
// Defaults are Figs. 8.4-8.5: l1 = 1, l2 = 2, k1 = 0.578, k2 = 2.289, m1 = m2 = 0.5, m3 = 1,
// c1 = c2 = c3 = c4 = 0.05. The figures do not give c_m; we take c_m = 0 (Fig. 8.3 lists only
// c1..c4 too). Default initial state: at rest in the closed well, phi = phi1 (Fig. 8.4 "beginning
// from the closed position"); for non-bistable parameters, at rest at the single well phi = pi/2.
// With the defaults phi1 = 1.1195, phi2 = 2.0221 = pi - phi1, l_c(phi1) = -0.0658 m and
// l_c(phi2) = +0.661 m: the centre of mass is just behind P when closed, the text's
// l_c(phi1) = -epsilon.
//
// Validation: all finite; l1 > 0 and l2 > l1 (else B0 vanishes at phi = pi/2 and phi* is not
// differentiable there); k1, k2 > 0 (both springs resistive, Sec. 8.1.1); m1 > 0 (at phi = pi/2
// the motion u = -l1 phi_dot moves only P and m1, so without m1 the reduced mass matrix is
// singular there); m3 > 0 (the links carry the shape's inertia); m2 >= 0; all c >= 0.
#pragma once

#include <cmath>
#include <optional>

#include "sleigh/models/planar_body.h"
#include "sleigh/models/system_model.h"

namespace sleigh::models {

struct CompliantParams {
  double l1 = 1.0;    // [m] short link, P to m3 and m4
  double l2 = 2.0;    // [m] long link, m3 and m4 to m2
  double k1 = 0.578;  // [N m/rad] torsional stiffness of the joint at P (m1)
  double k2 = 2.289;  // [N m/rad] torsional stiffness of the joint at m2
  double m1 = 0.5;    // [kg] node at the wheel P
  double m2 = 0.5;    // [kg] node on the axis
  double m3 = 1.0;    // [kg] each of the two side nodes (m4 = m3)
  double c1 = 0.05;   // [N s/m] longitudinal friction at P
  double c2 = 0.05;   // [N s/m] viscous friction on m2's velocity
  double c3 = 0.05;   // [N s/m] viscous friction on m3's velocity
  double c4 = 0.05;   // [N s/m] viscous friction on m4's velocity
  double c_m = 0.0;   // [N m s/rad] structural damping on phi_dot
};

// Pure helpers of Ch. 8.1 (templated where the engine needs them).
namespace compliant {

// phi* of (8.2): angle of a long link from -X_b.
template <class T>
T PhiStar(const CompliantParams& p, const T& phi) {
  using std::asin;
  using std::sin;
  return asin(p.l1 * sin(phi) / p.l2);
}

// B0(phi) = l2 cos phi* = sqrt(l2^2 - l1^2 sin^2 phi), of (8.6) and (8.9).
template <class T>
T B0(const CompliantParams& p, const T& phi) {
  using std::sin;
  using std::sqrt;
  const T s = sin(phi);
  return sqrt(p.l2 * p.l2 - p.l1 * p.l1 * s * s);
}

// V(phi), (8.2).
template <class T>
T Potential(const CompliantParams& p, const T& phi) {
  const T bend = 2.0 * phi - M_PI;
  const T star = PhiStar(p, phi);
  return 0.5 * p.k1 * bend * bend + 2.0 * p.k2 * star * star;
}

// dV/dphi = 2 k1 (2 phi - pi) + 4 k2 phi* l1 cos(phi) / B0(phi).
double PotentialSlope(const CompliantParams& p, double phi);

// l_c(phi), (8.9): x of the centre of mass in the body frame.
double CentreOfMass(const CompliantParams& p, double phi);

// Right-hand side of the corrected (8.3): l1 asin(l1/l2) / sqrt(l2^2 - l1^2).
double CriticalRatio(const CompliantParams& p);
// k1 / k2 below the critical ratio: two wells phi1 < pi/2 < phi2.
bool Bistable(const CompliantParams& p);

struct Minima {
  double phi1;  // [rad] closed well, < pi/2
  double phi2;  // [rad] open well, > pi/2
};
// The two minima of V on (0, pi) (roots of dV/dphi found by a sign scan and bisection to
// round-off); empty when the parameters are not bistable.
std::optional<Minima> Wells(const CompliantParams& p);

}  // namespace compliant

struct CompliantSystem {
  using Params = CompliantParams;
  static constexpr int kNq = 4;
  static constexpr int kNv = 3;
  static constexpr bool kHasClosedForm = false;

  static const ParamTable<Params>& Table();
  static const ModelInfo& Info();
  static void Validate(const Params& p);

  // Body-frame position b_i(phi) and db_i/dphi of the masses m1..m4, with their values.
  template <class T>
  struct Nodes {
    double m[4];
    Vec<T, 2> b[4];
    Vec<T, 2> db[4];
  };
  template <class T>
  static Nodes<T> BodyNodes(const Params& p, const T& phi) {
    using std::cos;
    using std::sin;
    const T c = cos(phi), s = sin(phi);
    const T b0 = compliant::B0(p, phi);
    const T db0 = -p.l1 * p.l1 * s * c / b0;  // dB0/dphi
    Nodes<T> n;
    n.m[0] = p.m1;
    n.b[0] << T(0.0), T(0.0);
    n.db[0] << T(0.0), T(0.0);
    n.m[1] = p.m2;
    n.b[1] << b0 - p.l1 * c, T(0.0);
    n.db[1] << db0 + p.l1 * s, T(0.0);
    n.m[2] = p.m3;
    n.b[2] << -p.l1 * c, p.l1 * s;
    n.db[2] << p.l1 * s, p.l1 * c;
    n.m[3] = p.m3;  // m4 = m3
    n.b[3] << -p.l1 * c, -p.l1 * s;
    n.db[3] << p.l1 * s, -p.l1 * c;
    return n;
  }

  template <class T>
  static Mat<T, 4, 4> MassMatrix(const Params& p, const Vec<T, 4>& q) {
    const Nodes<T> n = BodyNodes(p, q(3));
    Mat<T, 4, 4> M = Mat<T, 4, 4>::Zero();
    for (int i = 0; i < 4; ++i) {
      const Mat<T, 2, 4> J = PointMassJacobian(q(2), n.b[i], n.db[i]);
      M += T(n.m[i]) *
           (J.transpose() * J);  // T(): a matrix times double is not defined for nested AutoDiff
    }
    return M;
  }
  template <class T>
  static T Potential(const Params& p, const Vec<T, 4>& q) {
    return compliant::Potential(p, q(3));
  }
  template <class T>
  static Mat<T, 1, 4> Constraint(const Params&, const Vec<T, 4>& q) {
    return WheelConstraint(q, 0.0);  // (x, y) = P
  }
  template <class T>
  static Mat<T, 4, 3> KinematicMap(const Params&, const Vec<T, 4>& q) {
    Mat<T, 4, 3> S = WheelKinematicMap(q, 0.0);
    S(3, 2) = T(1.0);  // phi_dot = omega2
    return S;
  }
  template <class T>
  static T Rayleigh(const Params& p, const Vec<T, 4>& q, const Vec<T, 4>& q_dot) {
    const T u = ForwardSpeed(q, q_dot);
    T R = 0.5 * p.c1 * u * u + 0.5 * p.c_m * q_dot(3) * q_dot(3);
    const Nodes<T> n = BodyNodes(p, q(3));
    const double c[4] = {0.0, p.c2, p.c3, p.c4};
    for (int i = 1; i < 4; ++i) {
      const Vec<T, 2> v = PointMassJacobian(q(2), n.b[i], n.db[i]) * q_dot;
      R += 0.5 * c[i] * v.squaredNorm();
    }
    return R;
  }
  static Vec<double, 4> InputMap(const Params&, const Vec<double, 4>&) {
    return Vec<double, 4>(0.0, 0.0, 1.0, 0.0);
  }

  // At rest in the closed well phi1 (pi/2 when not bistable), Fig. 8.4.
  static Vec<double, 7> DefaultInitialState(const Params& p);

  // For ShapeWells: phi (x[3]) and its rate omega2 (x[6]); lower = phi1, upper = phi2.
  static std::optional<Wells> ShapeWells(const Params& p);
};

// Instantiated once, in compliant.cc (the AutoDiff Jacobian is heavy to compile).
extern template class SystemModel<CompliantSystem>;

}  // namespace sleigh::models
