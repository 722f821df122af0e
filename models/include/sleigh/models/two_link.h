// The two-link Chaplygin sleigh with a passive elastic joint, Ch. 7 (nondimensional).
//
// Units (Ch. 7's nondimensionalisation): masses in units of the total mass M, lengths in units of
// the width L of the sleigh, time in seconds; so torques are in M L^2/s^2. The reference is the
// one-link sleigh of one_link.h: a uniform rectangle of length 2 (along X_b) and width 1, contact
// point P at its rear end, centre of mass 1 ahead of P, inertia 5 gamma about it.
//
// Bodies. The sleigh is that rectangle cut across at distance 2 eps from P into
//   tail link: length 2 eps, mass eps, centre of mass eps ahead of P,
//              inertia gamma eps ((2 eps)^2 + 1);
//   head link: length 2 (1 - eps), mass 1 - eps, inertia gamma (1 - eps) ((2 (1 - eps))^2 + 1),
//              hinged to the tail at distance h from P; its centre of mass lies 1 - eps beyond
//              the hinge along the head's direction.
// (gamma = 1/12 for a uniform plate: I = gamma m (length^2 + width^2).) The joint carries a
// spring 1/2 K delta^2 and the input torque tau.
//
// Hinge position: h = 2 eps. Interpretation: the printed equations of Ch. 7 are reproduced term by
// term by the derivation below with h = 3 eps (the test checks M_22, M_23, M_33 and the right-hand
// side), but only h = 2 eps, the front end of the tail link, gives the same total centre of mass
// (1 ahead of P) and rotational inertia about P (5 gamma + 1, for gamma = 1/12) as the one-link
// sleigh at delta = 0, which the chapter states as the premise of its comparison. With h = 3 eps
// the centre of mass is at 1 + eps - eps^2. We implement h = 2 eps by default; the parameter
// hinge = h / eps selects the text's printed variant (hinge = 3), so that Ch. 7's figures can be
// made as printed beside the corrected ones. The printed M_23 also misses its closing
// parenthesis (after "+ 1").
//
// Coordinates q = (x, y, theta, delta): (x, y) = P (not the centre of mass), theta the heading of
// the tail link (X_b), delta the head's angle relative to the tail, counter-clockwise.
// Reduced velocities v = (u, omega1, omega2): u the velocity of P along X_b, omega1 = theta_dot,
// omega2 = delta_dot.
// Constraint: W q_dot = [-sin th, cos th, 0, 0] q_dot = 0. Kinematic map:
//   x_dot = u cos th, y_dot = u sin th, theta_dot = omega1, delta_dot = omega2.
// Potential V = 1/2 K delta^2. Rayleigh R = 1/2 c_u u^2 + 1/2 c_omega omega1^2 + 1/2 c_delta
// omega2^2 (u = x_dot cos th + y_dot sin th). Input B = (0, 0, 0, 1): the text's A cos(Omega t) is
// a periodic goal applied to tau.
//
// Reduced equations (closed form, derived by hand from the Lagrangian: X_b momentum balance,
// angular momentum about P, the delta equation). With tail (m_t, I_t, CoM at r_t from P), hinge h,
// head (m_h, I_h, CoM at r_h beyond the hinge), s = sin delta, c = cos delta, W = omega1 + omega2:
//   A = m_h r_h, D = m_t r_t + m_h h, H = m_h h r_h, J_h = I_h + m_h r_h^2,
//   M_b = [[m_t + m_h, -A s, -A s],
//          [-A s, I_t + m_t r_t^2 + m_h h^2 + J_h + 2 H c, J_h + H c],
//          [-A s, J_h + H c, J_h]],
//   g1 = A c W^2 + D omega1^2 - c_u u
//   g2 = H s omega2 (2 omega1 + omega2) - (A c + D) u omega1 - c_omega omega1
//   g3 = -A c u omega1 - H s omega1^2 - K delta - c_delta omega2 + tau,
//   M_b v_dot = g.
// Here (h = 2 eps, the default): A = (1 - eps)^2, D = eps (2 - eps), H = 2 eps (1 - eps)^2. The
// text's right-hand side has (3 - 2 eps) eps for D and 3 eps (1 - eps)^2 for H (h = 3 eps).
// Constraint force (lambda Y_b at P): the lateral rate of the total momentum,
//   lambda = D omega1_dot + A (W_dot c - W omega2 s) + omega1 ((m_t + m_h) u - A W s).
// Energy E = 1/2 v^T M_b v + 1/2 K delta^2.
//
// Defaults: Fig. 7.3, eps = 0.1, K = 10, c_u = c_omega = c_delta = 1, gamma = 1/12; initial state
// all zero (Fig. 7.2).
#pragma once

#include <cmath>

#include "sleigh/models/planar_body.h"
#include "sleigh/models/system_model.h"

namespace sleigh::models {

struct TwoLinkParams {
  double eps = 0.1;           // [1] size of the tail link: length 2 eps, mass eps
  double gamma = 1.0 / 12.0;  // [1] shape factor, I = gamma m (length^2 + width^2)
  double K = 10.0;            // [M L^2/s^2 per rad] joint spring, V = 1/2 K delta^2
  double c_u = 1.0;           // [M/s] longitudinal viscous friction
  double c_omega = 1.0;       // [M L^2/s] rotational damping of the tail link
  double c_delta = 1.0;       // [M L^2/s] damping of the joint
  double hinge = 2.0;         // [1] hinge distance from P in units of eps: 2 (default), 3 printed
};

// Mass distribution of the two links (see the header comment), all nondimensional.
struct TwoLinkGeometry {
  double m_tail, I_tail, r_tail;  // tail: mass, inertia about its CoM, CoM distance from P
  double hinge;                   // distance of the hinge from P along the tail
  double m_head, I_head, r_head;  // head: mass, inertia about its CoM, CoM distance beyond hinge
};

struct TwoLinkSystem {
  using Params = TwoLinkParams;
  static constexpr int kNq = 4;
  static constexpr int kNv = 3;
  static constexpr bool kHasClosedForm = true;

  static const ParamTable<Params>& Table();
  static const ModelInfo& Info();
  static void Validate(const Params& p);

  // The links for a given hinge position; the model uses Geometry(p) = Geometry(p, hinge eps).
  static TwoLinkGeometry Geometry(const Params& p, double hinge) {
    const double e = p.eps, f = 1.0 - p.eps;
    return {e, p.gamma * e * (4.0 * e * e + 1.0), e, hinge,
            f, p.gamma * f * (4.0 * f * f + 1.0), f};
  }
  static TwoLinkGeometry Geometry(const Params& p) { return Geometry(p, p.hinge * p.eps); }

  template <class T>
  static Mat<T, 4, 4> MassMatrix(const Params& p, const Vec<T, 4>& q) {
    using std::cos;
    using std::sin;
    const TwoLinkGeometry g = Geometry(p);
    const T st = sin(q(2)), ct = cos(q(2));
    const T sh = sin(q(2) + q(3)), ch = cos(q(2) + q(3));
    Mat<T, 4, 4> M = Mat<T, 4, 4>::Zero();
    Mat<T, 2, 4> Jt;                               // tail CoM: P + r_t X_b
    Jt << T(1.0), T(0.0), -g.r_tail * st, T(0.0),  //
        T(0.0), T(1.0), g.r_tail * ct, T(0.0);
    Mat<T, 1, 4> Wt;
    Wt << T(0.0), T(0.0), T(1.0), T(0.0);
    AddPlanarBody<T, 4>(g.m_tail, g.I_tail, Jt, Wt, &M);
    Mat<T, 2, 4> Jh;  // head CoM: P + h X_b + r_h (cos(th + d), sin(th + d))
    Jh << T(1.0), T(0.0), -g.hinge * st - g.r_head * sh, -g.r_head * sh,  //
        T(0.0), T(1.0), g.hinge * ct + g.r_head * ch, g.r_head * ch;
    Mat<T, 1, 4> Wh;
    Wh << T(0.0), T(0.0), T(1.0), T(1.0);
    AddPlanarBody<T, 4>(g.m_head, g.I_head, Jh, Wh, &M);
    return M;
  }
  template <class T>
  static T Potential(const Params& p, const Vec<T, 4>& q) {
    return 0.5 * p.K * q(3) * q(3);
  }
  template <class T>
  static Mat<T, 1, 4> Constraint(const Params&, const Vec<T, 4>& q) {
    return WheelConstraint(q, 0.0);  // (x, y) = P
  }
  template <class T>
  static Mat<T, 4, 3> KinematicMap(const Params&, const Vec<T, 4>& q) {
    Mat<T, 4, 3> S = WheelKinematicMap(q, 0.0);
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

  // M_b(delta) of the header comment for any geometry (tests use h = 3 eps too).
  static Mat<double, 3, 3> LockedInertia(const TwoLinkGeometry& g, double delta) {
    const double s = std::sin(delta), c = std::cos(delta);
    const double A = g.m_head * g.r_head, H = g.m_head * g.hinge * g.r_head;
    const double Jh = g.I_head + g.m_head * g.r_head * g.r_head;
    const double M22 =
        g.I_tail + g.m_tail * g.r_tail * g.r_tail + g.m_head * g.hinge * g.hinge + Jh + 2.0 * H * c;
    Mat<double, 3, 3> M;
    M << g.m_tail + g.m_head, -A * s, -A * s,  //
        -A * s, M22, Jh + H * c,               //
        -A * s, Jh + H * c, Jh;
    return M;
  }
  // g of the header comment for any geometry.
  static Vec<double, 3> Rhs(const TwoLinkGeometry& g, const Params& p, double delta,
                            const Vec<double, 3>& v, double tau) {
    const double s = std::sin(delta), c = std::cos(delta);
    const double u = v(0), w1 = v(1), w2 = v(2), W = w1 + w2;
    const double A = g.m_head * g.r_head, H = g.m_head * g.hinge * g.r_head;
    const double D = g.m_tail * g.r_tail + g.m_head * g.hinge;
    return Vec<double, 3>(A * c * W * W + D * w1 * w1 - p.c_u * u,
                          H * s * w2 * (2.0 * w1 + w2) - (A * c + D) * u * w1 - p.c_omega * w1,
                          -A * c * u * w1 - H * s * w1 * w1 - p.K * delta - p.c_delta * w2 + tau);
  }

  static void ClosedForm(const Params& p, const Vec<double, 4>& q, const Vec<double, 3>& v,
                         double tau, Vec<double, 3>* v_dot, double* lambda) {
    const TwoLinkGeometry g = Geometry(p);
    *v_dot = LockedInertia(g, q(3)).ldlt().solve(Rhs(g, p, q(3), v, tau));
    const double s = std::sin(q(3)), c = std::cos(q(3));
    const double A = g.m_head * g.r_head, D = g.m_tail * g.r_tail + g.m_head * g.hinge;
    const double W = v(1) + v(2), W_dot = (*v_dot)(1) + (*v_dot)(2);
    *lambda = D * (*v_dot)(1) + A * (W_dot * c - W * v(2) * s) +
              v(1) * ((g.m_tail + g.m_head) * v(0) - A * W * s);
  }

  // Fig. 7.2: all zero.
  static Vec<double, 7> DefaultInitialState(const Params&) { return Vec<double, 7>::Zero(); }
};

// Instantiated once, in two_link.cc (the AutoDiff Jacobian is heavy to compile).
extern template class SystemModel<TwoLinkSystem>;

}  // namespace sleigh::models
