// Kinematics of a point mass carried by a planar body with one shape coordinate, for models
// whose mass matrix is a sum of point masses (compliant, kresling).
//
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
