// The Chaplygin sleigh with a rotor on an elastic (Duffing) joint: Ch. 6, (6.1)-(6.2), (6.7).
//
// Bodies: as passive_rotor.h. The sleigh (mass m_c, inertia I_c about its centre C) touches the
// ground at P = C - b X_b (no lateral slip); a rotor (mass m_r, inertia I_r about its own centre
// of mass, at distance a from the hinge C) is hinged at C, now held by a torsional spring
//   V(delta) = k1 delta^2 + k2 delta^4          (Ch. 6; k2 >= 0, k1 of either sign).
// m = m_c + m_r.
//
// Coordinates q = (x, y, theta, delta): (x, y) = C (hinge and sleigh centre of mass), theta the
// heading of X_b, delta the rotor angle RELATIVE to the body, counter-clockwise: the rotor points
// along (cos delta, sin delta) in the body frame (the opposite sense to passive_rotor's delta).
// Reduced velocities v = (u, omega1, omega2): u the longitudinal velocity of X_b, omega1 =
// theta_dot, omega2 = delta_dot.
// Constraint: W q_dot = [-sin th, cos th, -b, 0] q_dot = 0. Kinematic map:
//   x_dot = u cos th - b omega1 sin th, y_dot = u sin th + b omega1 cos th, theta_dot = omega1,
//   delta_dot = omega2.
// Kinetic energy: T = 1/2 m_c |C_dot|^2 + 1/2 I_c th_dot^2 + 1/2 m_r |G_r_dot|^2
//                   + 1/2 I_r (th_dot + delta_dot)^2,   G_r = C + a (cos(th + d), sin(th + d)).
//
// Additions to the text (both default to zero, so the defaults are the text's model):
//   Rayleigh dissipation R = 1/2 c_u u^2 + 1/2 c_omega omega1^2 + 1/2 c_delta omega2^2 (2.3), with
//     u = x_dot cos th + y_dot sin th: a force -c_u u along X_b at C and torques on theta, delta;
//   a joint torque tau between body and rotor acting on delta: B = (0, 0, 0, 1).
//
// Reduced equations (closed form), (6.1)-(6.2) as printed plus the additions, d = delta:
//   M_b(d) v_dot = g,
//   M_b = [[m, -m_r a sin d, -m_r a sin d],
//          [-m_r a sin d, I_c + I_r + m b^2 + m_r a^2 + 2 a b m_r cos d, M_23],
//          [-m_r a sin d, M_23, I_r + m_r a^2]],   M_23 = m_r a b cos d + I_r + m_r a^2    (6.2)
//   g1 = omega1^2 (m_r a cos d + m b) + m_r a omega2^2 cos d + 2 a m_r omega1 omega2 cos d - c_u u
//   g2 = m_r a b omega2^2 sin d + 2 m_r a b omega1 omega2 sin d - u omega1 (m_r a cos d + m b)
//        - c_omega omega1
//   g3 = -m_r a u omega1 cos d - m_r a b omega1^2 sin d - 2 k1 d - 4 k2 d^3 - c_delta omega2 + tau
//                                                                                         (6.1)
// (6.1)-(6.2) as printed follow from the Lagrangian (row 2 rightly has no spring term: the spring
// is internal and the column omega1 of S rotates body and rotor together); the engine test holds
// them equal to the engine. M_b is positive definite for every d iff m > 0, I_c + m b^2 > 0 and
// I_r + m_r m_c a^2 / m > 0 (as passive_rotor.h after the change omega1 + omega2 -> omega).
// Constraint force (lambda Y_b at P): lateral component of the rate of the total momentum,
//   lambda = m b omega1_dot + m_r a (W_dot cos d - W omega2 sin d) + omega1 (m u - m_r a W sin d),
//   W = omega1 + omega2 (the rotor's absolute rate).
// Energy E = 1/2 v^T M_b v + V(d); conserved without dissipation and torque.
// Equilibria (6.5): u = sqrt(2 E / m), omega1 = omega2 = delta = 0 (a family in E).
// Trap: the minima of V for k1 < 0 < k2 are at d = +-sqrt(-k1 / (2 k2)); the text's Sec. 6.2
// prints +-sqrt(-k2/k1). For case 7 (k1 = -7, k2 = 1) they are +-sqrt(7/2).
//
// Stability of the line motions (Sec. 6.2; tests/models/elastic_rotor_test.cc computes the
// eigenvalues of the energy-restricted Jacobian D f_R of (6.6) with the scaling (6.7), K = l =
// m = 1): case 1 (k1 = 1, k2 = 0) has its Hopf point at eps = 1/sqrt(2) exactly, for every E and
// k1 > 0 (Routh-Hurwitz on the linearisation at delta = 0), as the text's 0.707. Case 7
// (k1 = -7, k2 = 1, delta = sqrt(7/2)) is not reproduced: we find a rank-1 saddle below
// eps = 0.1926, a stable focus up to the Hopf point eps = 0.8639, for either reading of E = 1
// (total energy, or u = sqrt(2 E / m)); the text reports 0.349, 0.351 and 0.698. The continuation
// tool (sleigh-analyze continue: AutoDiff Jacobian restricted to the energy level, events
// bisected to 1e-6) confirms both values (tests/analysis/continuation_test.cc); D f_R at the
// text's printed well sqrt(-k2/k1), not a fixed point, is a rank-1 saddle for every eps (no
// transition either), so no reading we found gives the text's three values.
// Circles (Sec. 6.3, case 9, eps = 0.35, k1 = -7, k2 = 1): cos(delta*) = -m b / (m_r a), and on
// the branch E(omega1^2 = X) = 1/2 (alpha / X + beta X) + V(delta*) (alpha = V'(delta*)^2 / (m
// b^2), beta = M_22 - (m_r a sin delta*)^2 / m), so circles exist above E = sqrt(alpha beta) +
// V(delta*) = 52.603 (a fold; the text: 4.7) and xi_1 (the larger omega1) is a stable focus from
// there up to its Hopf point at E = 590.91 (the text: 208.1); xi_2 is a saddle throughout, as the
// text says. client/analyze/figures/gallery/ch6.md has the figures.
//
// Scaled parameters (6.7): eps, K, m, l = a + b (k1, k2 and the dissipation are shared):
//   m_c = eps m, m_r = (1 - eps) m, b = eps l, a = (1 - eps) l, I_c = K m_c b^2, I_r = K m_r a^2.
// (This K is Ch. 6's inertia factor, unrelated to passive_rotor's K.) Mixing m_c, I_c, m_r, I_r,
// a, b with eps, K, m, l is an error.
// Defaults: Fig. 6.1, eps = 0.3, K = 1, k1 = 1, k2 = 0, l = 1, m = 1, i.e. m_c = 0.3, m_r = 0.7,
// b = 0.3, a = 0.7, I_c = 0.027, I_r = 0.343. Fig. 6.1 gives no initial condition; ours starts at
// rest with the spring wound to delta = 1 rad (E = k1 = 1, the energy of Fig. 6.2) and, like
// Fig. 6.1, converges to a straight line with u -> sqrt(2 E / m).
#pragma once

#include <cmath>

#include "sleigh/models/planar_body.h"
#include "sleigh/models/system_model.h"

namespace sleigh::models {

struct ElasticRotorParams {
  double m_c = 0.3;      // [kg] mass of the sleigh body
  double I_c = 0.027;    // [kg m^2] moment of inertia of the body about C
  double m_r = 0.7;      // [kg] mass of the rotor
  double I_r = 0.343;    // [kg m^2] moment of inertia of the rotor about its own centre of mass
  double a = 0.7;        // [m] distance from the hinge C to the rotor's centre of mass
  double b = 0.3;        // [m] distance from the contact point P forward to C
  double k1 = 1.0;       // [N m / rad^2] quadratic spring coefficient, V = k1 d^2 + k2 d^4
  double k2 = 0.0;       // [N m / rad^4] quartic spring coefficient (>= 0)
  double c_u = 0.0;      // [N s/m] longitudinal viscous friction
  double c_omega = 0.0;  // [N m s/rad] rotational damping of the body
  double c_delta = 0.0;  // [N m s/rad] damping of the joint
};

// The scaled set of (6.7).
struct ElasticRotorScaledParams {
  double eps = 0.3;  // [1] m_c/m = b/(a + b)
  double K = 1.0;    // [1] I_c = K m_c b^2, I_r = K m_r a^2
  double m = 1.0;    // [kg] total mass
  double l = 1.0;    // [m] a + b
};

struct ElasticRotorSystem {
  using Params = ElasticRotorParams;
  using ScaledParams = ElasticRotorScaledParams;
  static constexpr int kNq = 4;
  static constexpr int kNv = 3;
  static constexpr bool kHasClosedForm = true;

  static const ParamTable<Params>& Table();
  static const ParamTable<ScaledParams>& ScaledTable();
  static const ModelInfo& Info();
  static void Validate(const Params& p);
  static void ValidateScaled(const ScaledParams& s);
  static Params FromScaled(const ScaledParams& s);
  static bool ReplacedByScaled(const std::string& name);

  template <class T>
  static Mat<T, 4, 4> MassMatrix(const Params& p, const Vec<T, 4>& q) {
    using std::cos;
    using std::sin;
    const T phi = q(2) + q(3);  // absolute rotor angle
    const T sp = sin(phi), cp = cos(phi);
    Mat<T, 4, 4> M = Mat<T, 4, 4>::Zero();
    Mat<T, 2, 4> Jc;                       // body centre of mass C = (x, y)
    Jc << T(1.0), T(0.0), T(0.0), T(0.0),  //
        T(0.0), T(1.0), T(0.0), T(0.0);
    Mat<T, 1, 4> Wc;
    Wc << T(0.0), T(0.0), T(1.0), T(0.0);
    AddPlanarBody<T, 4>(p.m_c, p.I_c, Jc, Wc, &M);
    Mat<T, 2, 4> Jr;  // rotor centre of mass C + a (cos(th + d), sin(th + d))
    Jr << T(1.0), T(0.0), -p.a * sp, -p.a * sp,  //
        T(0.0), T(1.0), p.a * cp, p.a * cp;
    Mat<T, 1, 4> Wr;
    Wr << T(0.0), T(0.0), T(1.0), T(1.0);
    AddPlanarBody<T, 4>(p.m_r, p.I_r, Jr, Wr, &M);
    return M;
  }
  template <class T>
  static T Potential(const Params& p, const Vec<T, 4>& q) {
    const T d2 = q(3) * q(3);
    return p.k1 * d2 + p.k2 * d2 * d2;
  }
  template <class T>
  static Mat<T, 1, 4> Constraint(const Params& p, const Vec<T, 4>& q) {
    return WheelConstraint(q, p.b);  // P = C - b X_b
  }
  template <class T>
  static Mat<T, 4, 3> KinematicMap(const Params& p, const Vec<T, 4>& q) {
    Mat<T, 4, 3> S = WheelKinematicMap(q, p.b);
    S(3, 2) = T(1.0);  // delta_dot = omega2
    return S;
  }
  template <class T>
  static T Rayleigh(const Params& p, const Vec<T, 4>& q, const Vec<T, 4>& q_dot) {
    const T u = ForwardSpeed(q, q_dot);
    return 0.5 * p.c_u * u * u + 0.5 * p.c_omega * q_dot(2) * q_dot(2) +
           0.5 * p.c_delta * q_dot(3) * q_dot(3);
  }
  static Vec<double, 4> InputMap(const Params&, const Vec<double, 4>&) {
    return Vec<double, 4>(0.0, 0.0, 0.0, 1.0);
  }

  // (6.1)-(6.2) plus dissipation and joint torque; lambda from the lateral momentum balance.
  static void ClosedForm(const Params& p, const Vec<double, 4>& q, const Vec<double, 3>& v,
                         double tau, Vec<double, 3>* v_dot, double* lambda) {
    const double m = p.m_c + p.m_r, d = q(3), sd = std::sin(d), cd = std::cos(d);
    const double u = v(0), w1 = v(1), w2 = v(2);
    const double ra = p.m_r * p.a, Jr = p.I_r + ra * p.a;
    Mat<double, 3, 3> M;
    M << m, -ra * sd, -ra * sd,                                                          //
        -ra * sd, p.I_c + m * p.b * p.b + Jr + 2.0 * ra * p.b * cd, ra * p.b * cd + Jr,  //
        -ra * sd, ra * p.b * cd + Jr, Jr;
    const double lever = ra * cd + m * p.b;
    const Vec<double, 3> g(
        w1 * w1 * lever + ra * w2 * w2 * cd + 2.0 * ra * w1 * w2 * cd - p.c_u * u,
        ra * p.b * w2 * w2 * sd + 2.0 * ra * p.b * w1 * w2 * sd - u * w1 * lever - p.c_omega * w1,
        -ra * u * w1 * cd - ra * p.b * w1 * w1 * sd - 2.0 * p.k1 * d - 4.0 * p.k2 * d * d * d -
            p.c_delta * w2 + tau);
    *v_dot = M.ldlt().solve(g);
    const double W = w1 + w2, W_dot = (*v_dot)(1) + (*v_dot)(2);
    *lambda = m * p.b * (*v_dot)(1) + ra * (W_dot * cd - W * w2 * sd) + w1 * (m * u - ra * W * sd);
  }

  // At rest with the spring wound to delta = 1 rad (see the header comment).
  static Vec<double, 7> DefaultInitialState(const Params&) {
    Vec<double, 7> x0 = Vec<double, 7>::Zero();
    x0(3) = 1.0;
    return x0;
  }
};

// Instantiated once, in elastic_rotor.cc (the AutoDiff Jacobian is heavy to compile).
extern template class SystemModel<ElasticRotorSystem>;

}  // namespace sleigh::models
