// Mass matrices of planar multibody models, one rigid body at a time.
//
// A planar rigid body of mass m and moment of inertia I about its own centre of mass G adds
//   T_body = 1/2 m |G_dot|^2 + 1/2 I phi_dot^2,   G_dot = Jp(q) q_dot,  phi_dot = Jw q_dot
// to the kinetic energy, i.e. M(q) += m Jp^T Jp + I Jw^T Jw (Jp: 2 x N, world frame; Jw: 1 x N).
// Written with plain loops so that T may be an AutoDiff scalar (see engine.h); no allocation.
#pragma once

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

}  // namespace sleigh::models
