// The one-link Chaplygin sleigh of Ch. 7 (nondimensional), the reference for two_link.h.
//
// Units as two_link.h: mass in units of the total mass M, lengths in units of the width L, time
// in seconds. The sleigh is a uniform rectangle of length 2 (along X_b) and width 1; the runner
// touches the ground at P, the rear end; the centre of mass G is 1 ahead of P; the moment of
// inertia about G is I = gamma (2^2 + 1^2) = 5 gamma (gamma = 1/12 for a uniform plate).
//
// Coordinates q = (x, y, theta): (x, y) = P (not the centre of mass), theta the heading of X_b.
// Reduced velocities v = (u, omega): u the velocity of P along X_b, omega = theta_dot.
// Constraint: W q_dot = [-sin th, cos th, 0] q_dot = 0; kinematic map x_dot = u cos th,
// y_dot = u sin th, theta_dot = omega.
// Lagrangian L = 1/2 |G_dot|^2 + 1/2 5 gamma theta_dot^2, G = P + X_b. Rayleigh
// R = 1/2 c_u u^2 + 1/2 c_omega omega^2 (u = x_dot cos th + y_dot sin th). Input: a torque tau on
// the body, B = (0, 0, 1); the text's A cos(Omega t) is a periodic goal applied to tau.
// Closed form (Ch. 7):
//   u_dot = omega^2 - c_u u,   (5 gamma + 1) omega_dot = -u omega + tau - c_omega omega,
// and the constraint force lambda Y_b at P from the lateral momentum balance,
//   lambda = omega_dot + u omega.
// Energy E = 1/2 (u^2 + (5 gamma + 1) omega^2).
// This is the viscous sleigh (3.1)-(3.2) with m = b = 1, I = 5 gamma, but with (x, y) at P and a
// rotational damping c_omega.
// Defaults: gamma = 1/12, c_u = c_omega = 1 (Ch. 7); initial state all zero (Fig. 7.2).
#pragma once

#include <cmath>

#include "sleigh/models/planar_body.h"
#include "sleigh/models/system_model.h"

namespace sleigh::models {

struct OneLinkParams {
  double gamma = 1.0 / 12.0;  // [1] shape factor, I = gamma (2^2 + 1^2) about the centre of mass
  double c_u = 1.0;           // [M/s] longitudinal viscous friction
  double c_omega = 1.0;       // [M L^2/s] rotational damping
};

struct OneLinkSystem {
  using Params = OneLinkParams;
  static constexpr int kNq = 3;
  static constexpr int kNv = 2;
  static constexpr bool kHasClosedForm = true;

  static const ParamTable<Params>& Table();
  static const ModelInfo& Info();
  static void Validate(const Params& p);

  template <class T>
  static Mat<T, 3, 3> MassMatrix(const Params& p, const Vec<T, 3>& q) {
    using std::cos;
    using std::sin;
    Mat<T, 3, 3> M = Mat<T, 3, 3>::Zero();
    Mat<T, 2, 3> J;                   // centre of mass G = P + X_b
    J << T(1.0), T(0.0), -sin(q(2)),  //
        T(0.0), T(1.0), cos(q(2));
    Mat<T, 1, 3> Wg;
    Wg << T(0.0), T(0.0), T(1.0);
    AddPlanarBody<T, 3>(1.0, 5.0 * p.gamma, J, Wg, &M);
    return M;
  }
  template <class T>
  static T Potential(const Params&, const Vec<T, 3>&) {
    return T(0.0);
  }
  template <class T>
  static Mat<T, 1, 3> Constraint(const Params&, const Vec<T, 3>& q) {
    return WheelConstraint(q, 0.0);  // (x, y) = P
  }
  template <class T>
  static Mat<T, 3, 2> KinematicMap(const Params&, const Vec<T, 3>& q) {
    return WheelKinematicMap(q, 0.0);
  }
  template <class T>
  static T Rayleigh(const Params& p, const Vec<T, 3>& q, const Vec<T, 3>& q_dot) {
    const T u = ForwardSpeed(q, q_dot);
    return 0.5 * p.c_u * u * u + 0.5 * p.c_omega * q_dot(2) * q_dot(2);
  }
  static Vec<double, 3> InputMap(const Params&, const Vec<double, 3>&) {
    return Vec<double, 3>(0.0, 0.0, 1.0);
  }

  // Ch. 7's one-link equations.
  static void ClosedForm(const Params& p, const Vec<double, 3>&, const Vec<double, 2>& v,
                         double tau, Vec<double, 2>* v_dot, double* lambda) {
    const double u = v(0), w = v(1);
    (*v_dot)(0) = w * w - p.c_u * u;
    (*v_dot)(1) = (-u * w + tau - p.c_omega * w) / (5.0 * p.gamma + 1.0);
    *lambda = (*v_dot)(1) + u * w;
  }

  // Fig. 7.2: all zero.
  static Vec<double, 5> DefaultInitialState(const Params&) { return Vec<double, 5>::Zero(); }
};

// Instantiated once, in one_link.cc (the AutoDiff Jacobian is heavy to compile).
extern template class SystemModel<OneLinkSystem>;

}  // namespace sleigh::models
