// Mass matrices of planar multibody models, one rigid body at a time, and the runner's
// constraint with its kinematic map.
//
// A planar rigid body of mass m and moment of inertia I about its own centre of mass G adds
//   T_body = 1/2 m |G_dot|^2 + 1/2 I phi_dot^2,   G_dot = Jp(q) q_dot,  phi_dot = Jw q_dot
// to the kinetic energy, i.e. M(q) += m Jp^T Jp + I Jw^T Jw (Jp: 2 x N, world frame; Jw: 1 x N).
// Written with plain loops so that T may be an AutoDiff scalar (see engine.h); no allocation.
//
// Point masses on a body with one shape coordinate (compliant, kresling), PointMassJacobian:
// q = (x, y, theta, r): (x, y) is the body-frame origin in the world frame, theta the heading of
// X_b, r the shape coordinate. A mass at body-frame position b(r) sits at
//   p = (x, y) + R(theta) b(r),   R(theta) = [cos -sin; sin cos],
// and moves with p_dot = J(q) q_dot, where the 2 x 4 Jacobian is
//   J = [ I_2 | R'(theta) b(r) | R(theta) b'(r) ],   R'(theta) b = R(theta) (-b_y, b_x).
// Its kinetic energy 1/2 m |p_dot|^2 contributes m J^T J to the mass matrix M(q) of (2.1).
// Templated on the scalar so the engine can differentiate it; fixed size, no allocation.
//
// The runner, WheelConstraint / WheelKinematicMap / ForwardSpeed: every model has
// q = (x, y, theta, r...) with (x, y) a reference point on the body axis X_b = (cos theta,
// sin theta), and one runner (wheel, knife edge) at the contact point P = (x, y) - a X_b, a
// body-frame distance a behind the reference point (a = 0: the reference point is P). P cannot
// slip along Y_b = (-sin theta, cos theta); since P_dot = (x_dot, y_dot) - a theta_dot Y_b,
//   W(q) q_dot = -sin theta x_dot + cos theta y_dot - a theta_dot = 0,
//   W(q) = [-sin theta, cos theta, -a, 0 ... 0]                                   (2.2)
// (the shape does not move P). With the reduced velocities v = (u, omega, ...), u the
// longitudinal velocity of the body axis (the same at the reference point and at P) and
// omega = theta_dot, the pose rows of the kinematic map (2.6)-(2.7) are
//   x_dot = u cos theta - a omega sin theta,  y_dot = u sin theta + a omega cos theta,
//   theta_dot = omega,
// and u itself is
//   u = x_dot cos theta + y_dot sin theta.
// The shape rows of S differ between the models (a relative angle of two rates, or the shape
// rate itself) and stay in each model, with the model's own equations.
#pragma once

#include <cmath>

#include "sleigh/models/engine.h"

namespace sleigh::models {

template <class T, int N>
void AddPlanarBody(double mass, double inertia, const Mat<T, 2, N>& Jp, const Mat<T, 1, N>& Jw,
                   Mat<T, N, N>* M) {
  for (int j = 0; j < N; ++j)
    for (int k = 0; k < N; ++k)
      (*M)(j, k) +=
          mass * (Jp(0, j) * Jp(0, k) + Jp(1, j) * Jp(1, k)) + inertia * Jw(0, j) * Jw(0, k);
}

// b and db = b'(r) in body coordinates; theta the heading.
template <class T>
Mat<T, 2, 4> PointMassJacobian(const T& theta, const Vec<T, 2>& b, const Vec<T, 2>& db) {
  using std::cos;
  using std::sin;
  const T c = cos(theta), s = sin(theta);
  Mat<T, 2, 4> J;
  J << T(1.0), T(0.0), -s * b(0) - c * b(1), c * db(0) - s * db(1),  //
      T(0.0), T(1.0), c * b(0) - s * b(1), s * db(0) + c * db(1);
  return J;
}

// W(q) of the header comment: 1 x N, the runner a behind the reference point.
template <class T, int N>
Mat<T, 1, N> WheelConstraint(const Vec<T, N>& q, double a) {
  using std::cos;
  using std::sin;
  Mat<T, 1, N> W = Mat<T, 1, N>::Zero();
  W(0, 0) = -sin(q(2));
  W(0, 1) = cos(q(2));
  W(0, 2) = T(-a);
  return W;
}

// S(q), N x (N - 1), with the pose rows of the header comment (columns u and omega) and zeros
// elsewhere: the caller fills the shape rows 3 .. N - 1.
template <class T, int N>
Mat<T, N, N - 1> WheelKinematicMap(const Vec<T, N>& q, double a) {
  using std::cos;
  using std::sin;
  const T c = cos(q(2)), s = sin(q(2));
  Mat<T, N, N - 1> S = Mat<T, N, N - 1>::Zero();
  S(0, 0) = c;
  S(0, 1) = -a * s;
  S(1, 0) = s;
  S(1, 1) = a * c;
  S(2, 1) = T(1.0);
  return S;
}

// u = x_dot cos theta + y_dot sin theta: the velocity of the body axis along X_b [m/s].
template <class T, int N>
T ForwardSpeed(const Vec<T, N>& q, const Vec<T, N>& q_dot) {
  using std::cos;
  using std::sin;
  return q_dot(0) * cos(q(2)) + q_dot(1) * sin(q(2));
}

}  // namespace sleigh::models
