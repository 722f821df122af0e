// The classical Chaplygin sleigh, Example 2.0.1 of the dissertation.
//
// Frame and coordinates: q = (x, y, theta). (x, y) is the centre of mass C; theta is the heading
// of the body axis X_b. The runner touches the ground at P = C - b X_b and cannot slip sideways:
//   W(q) q_dot = [-sin theta, cos theta, -b] q_dot = 0                              (Ex. 2.0.1)
// Reduced velocities v = (u, omega): u is the longitudinal velocity of the body axis (the same
// at C and at P), omega = theta_dot. Kinematic map (2.6)-(2.7):
//   x_dot = u cos theta - b omega sin theta,  y_dot = u sin theta + b omega cos theta.
// Lagrangian L = 1/2 m (x_dot^2 + y_dot^2) + 1/2 J theta_dot^2; no potential, no dissipation,
// no actuator.
// Closed form (2.15):
//   u_dot = b omega^2,  omega_dot = -m b u omega / (J + m b^2),  lambda = J m u omega / (J + m
//   b^2).
// Note: (2.10)-(2.11) print m x_ddot = -lambda cos theta and m y_ddot = lambda sin theta; with the
// constraint row above the force W^T lambda is lambda (-sin theta, cos theta, -b), i.e. sin and
// cos are swapped in the text. (2.12) and (2.15) agree with W^T lambda; we use that convention.
// Energy E = 1/2 m u^2 + 1/2 (J + m b^2) omega^2 is conserved.
#pragma once

#include <cmath>

#include "sleigh/models/planar_body.h"
#include "sleigh/models/system_model.h"

namespace sleigh::models {

struct ChaplyginParams {
  double m = 1.0;  // [kg] mass
  double J = 1.0;  // [kg m^2] moment of inertia about the centre of mass C
  double b = 1.0;  // [m] distance from the contact point P forward to C
};

struct ChaplyginSystem {
  using Params = ChaplyginParams;
  static constexpr int kNq = 3;
  static constexpr int kNv = 2;
  static constexpr bool kHasClosedForm = true;

  static const ParamTable<Params>& Table();
  static const ModelInfo& Info();
  static void Validate(const Params& p);

  template <class T>
  static Mat<T, 3, 3> MassMatrix(const Params& p, const Vec<T, 3>& /*q*/) {
    Mat<T, 3, 3> M = Mat<T, 3, 3>::Zero();
    M(0, 0) = T(p.m);
    M(1, 1) = T(p.m);
    M(2, 2) = T(p.J);
    return M;
  }
  template <class T>
  static T Potential(const Params&, const Vec<T, 3>&) {
    return T(0.0);
  }
  template <class T>
  static Mat<T, 1, 3> Constraint(const Params& p, const Vec<T, 3>& q) {
    return WheelConstraint(q, p.b);  // P = C - b X_b
  }
  template <class T>
  static Mat<T, 3, 2> KinematicMap(const Params& p, const Vec<T, 3>& q) {
    return WheelKinematicMap(q, p.b);
  }
  template <class T>
  static T Rayleigh(const Params&, const Vec<T, 3>&, const Vec<T, 3>&) {
    return T(0.0);
  }
  static Vec<double, 3> InputMap(const Params&, const Vec<double, 3>&) {
    return Vec<double, 3>::Zero();
  }

  // (2.15).
  static void ClosedForm(const Params& p, const Vec<double, 3>& /*q*/, const Vec<double, 2>& v,
                         double /*tau*/, Vec<double, 2>* v_dot, double* lambda) {
    const double u = v(0), omega = v(1);
    const double alpha = p.J + p.m * p.b * p.b;
    (*v_dot)(0) = p.b * omega * omega;
    (*v_dot)(1) = -p.m * p.b * u * omega / alpha;
    *lambda = p.J * p.m * u * omega / alpha;
  }

  // Fig. 2.1: u(0) = 0, omega(0) = 1.
  static Vec<double, 5> DefaultInitialState(const Params&) {
    Vec<double, 5> x0 = Vec<double, 5>::Zero();
    x0(4) = 1.0;
    return x0;
  }
};

// Instantiated once, in chaplygin.cc (the AutoDiff Jacobian is heavy to compile).
extern template class SystemModel<ChaplyginSystem>;

}  // namespace sleigh::models
