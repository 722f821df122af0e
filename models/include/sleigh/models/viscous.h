// The viscous Chaplygin sleigh driven by an internal rotor, (3.1)-(3.2) and (4.1)-(4.3).
//
// Same geometry and coordinates as chaplygin.h: q = (x, y, theta), (x, y) the centre of mass C,
// contact point P = C - b X_b, constraint [-sin theta, cos theta, -b] q_dot = 0, v = (u, omega).
// Dissipation at P along the runner (Ch. 3): R = 1/2 c u^2 = 1/2 c (x_dot cos th + y_dot sin th)^2.
// Input: the rotor's reaction torque tau acts on the body, B = (0, 0, 1).
// Closed form (3.1)-(3.2):
//   u_dot = b omega^2 - (c/m) u,   omega_dot = (-m b u omega + tau) / (I + m b^2),
// and the constraint force from the lateral balance at C, m (b omega_dot + u omega) = lambda.
// Defaults m = 1, I = 1.5, b = 1, c = 0.5 are the parameters of Fig. 3.1: they are the unique
// values for which (3.6) with A = 2, Omega = 1 gives the printed u_c = 0.6341, A_u = 0.1103,
// B_u = 0.1071, A_w = 0.2069, B_w = -0.7689 (the text does not list them; solved from (3.6)).
// Fig. 4.2 uses m = b = I = c = 1.
#pragma once

#include <cmath>

#include "sleigh/models/planar_body.h"
#include "sleigh/models/system_model.h"

namespace sleigh::models {

struct ViscousParams {
  double m = 1.0;  // [kg] mass
  double I = 1.5;  // [kg m^2] moment of inertia about C
  double b = 1.0;  // [m] distance from P forward to C
  double c = 0.5;  // [N s/m] viscous friction coefficient at P along the runner
};

struct ViscousSystem {
  using Params = ViscousParams;
  static constexpr int kNq = 3;
  static constexpr int kNv = 2;
  static constexpr bool kHasClosedForm = true;

  static const ParamTable<Params>& Table();
  static const ModelInfo& Info();
  static void Validate(const Params& p);

  template <class T>
  static Mat<T, 3, 3> MassMatrix(const Params& p, const Vec<T, 3>&) {
    Mat<T, 3, 3> M = Mat<T, 3, 3>::Zero();
    M(0, 0) = T(p.m);
    M(1, 1) = T(p.m);
    M(2, 2) = T(p.I);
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
  static T Rayleigh(const Params& p, const Vec<T, 3>& q, const Vec<T, 3>& q_dot) {
    const T u = ForwardSpeed(q, q_dot);
    return 0.5 * p.c * u * u;
  }
  static Vec<double, 3> InputMap(const Params&, const Vec<double, 3>&) {
    return Vec<double, 3>(0.0, 0.0, 1.0);
  }

  // (3.1)-(3.2).
  static void ClosedForm(const Params& p, const Vec<double, 3>&, const Vec<double, 2>& v,
                         double tau, Vec<double, 2>* v_dot, double* lambda) {
    const double u = v(0), omega = v(1);
    (*v_dot)(0) = p.b * omega * omega - p.c / p.m * u;
    (*v_dot)(1) = (-p.m * p.b * u * omega + tau) / (p.I + p.m * p.b * p.b);
    *lambda = p.m * (p.b * (*v_dot)(1) + u * omega);
  }

  // Fig. 3.1: starts at rest.
  static Vec<double, 5> DefaultInitialState(const Params&) { return Vec<double, 5>::Zero(); }
};

// Instantiated once, in viscous.cc (the AutoDiff Jacobian is heavy to compile).
extern template class SystemModel<ViscousSystem>;

}  // namespace sleigh::models
