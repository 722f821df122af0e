// The Jacobian of a closed form, for Systems that write their reduced equations for any scalar:
//   ReducedTerms<T>(p, q, v, tau, &M_r, &r)      M_r(q) v_dot = r(q, v, tau)
// (passive_rotor). Forward AutoDiff over (x, tau) through M_r, r and q_dot = S(q) v, then
//   d v_dot / dz = M_r^-1 (dr/dz - (dM_r/dz) v_dot),   z = (x, tau),
// solved with the same double LDL^T as v_dot itself: no AutoDiff through the factorisation and
// no nesting, ~0.5 us for the passive rotor against ~50 us for the engine's nested AutoDiff
// (engine.h). Benettin's variational equations need one Jacobian per right-hand side.
#pragma once

#include <type_traits>

#include "sleigh/models/engine.h"

namespace sleigh::models {

template <class System, class = void>
struct HasReducedTerms : std::false_type {};
template <class System>
struct HasReducedTerms<System, std::void_t<decltype(&System::template ReducedTerms<double>)>>
    : std::true_type {};

// dfdx (nx x nx, column-major) and dfdtau (nx) of x_dot = (S(q) v, v_dot).
template <class System>
void ClosedFormJacobian(const typename System::Params& p, const Vec<double, System::kNq>& q,
                        const Vec<double, System::kNv>& v, double tau,
                        Mat<double, System::kNq + System::kNv, System::kNq + System::kNv>* dfdx,
                        Vec<double, System::kNq + System::kNv>* dfdtau) {
  constexpr int kNq = System::kNq, kNv = System::kNv, kNx = kNq + kNv;
  using D = Vec<double, kNx + 1>;
  using AD = Eigen::AutoDiffScalar<D>;
  Vec<AD, kNq> q_ad;
  Vec<AD, kNv> v_ad;
  for (int i = 0; i < kNq; ++i) q_ad(i) = AD(q(i), D::Unit(i));
  for (int i = 0; i < kNv; ++i) v_ad(i) = AD(v(i), D::Unit(kNq + i));
  const AD tau_ad(tau, D::Unit(kNx));
  Mat<AD, kNv, kNv> M_ad;
  Vec<AD, kNv> r_ad;
  System::template ReducedTerms<AD>(p, q_ad, v_ad, tau_ad, &M_ad, &r_ad);
  const Vec<AD, kNq> q_dot = System::template KinematicMap<AD>(p, q_ad) * v_ad;

  Mat<double, kNv, kNv> M_r;
  Vec<double, kNv> r;
  for (int j = 0; j < kNv; ++j) {
    r(j) = r_ad(j).value();
    for (int k = 0; k < kNv; ++k) M_r(j, k) = M_ad(j, k).value();
  }
  const auto ldlt = M_r.ldlt();
  const Vec<double, kNv> v_dot = ldlt.solve(r);
  Mat<double, kNv, kNx + 1> d_rhs;
  for (int j = 0; j < kNv; ++j) {
    D row = r_ad(j).derivatives();
    for (int k = 0; k < kNv; ++k) row -= M_ad(j, k).derivatives() * v_dot(k);
    d_rhs.row(j) = row.transpose();
  }
  const Mat<double, kNv, kNx + 1> d_v_dot = ldlt.solve(d_rhs);
  for (int j = 0; j < kNq; ++j) {
    dfdx->row(j) = q_dot(j).derivatives().template head<kNx>().transpose();
    (*dfdtau)(j) = q_dot(j).derivatives()(kNx);
  }
  dfdx->template bottomRows<kNv>() = d_v_dot.template leftCols<kNx>();
  dfdtau->template tail<kNv>() = d_v_dot.col(kNx);
}

}  // namespace sleigh::models
