// Mass matrices of planar multibody models, one rigid body at a time.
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

}  // namespace sleigh::models
