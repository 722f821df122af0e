// The generic nonholonomic engine: reduced equations of motion from a model described as data.
//
// A System supplies, templated on the scalar type T (double or an AutoDiff scalar):
//   kNq, kNv                      number of generalized coordinates and reduced velocities
//   MassMatrix<T>(p, q)           M(q), nq x nq, kinetic energy T = 1/2 q_dot^T M q_dot   (2.1)
//   Potential<T>(p, q)            V(q)                                                     (2.1)
//   Constraint<T>(p, q)           W(q), (nq - nv) x nq, Pfaffian constraint W q_dot = 0    (2.2)
//   Rayleigh<T>(p, q, q_dot)      R(q, q_dot), Rayleigh dissipation                        (2.3)
//   KinematicMap<T>(p, q)         S(q), nq x nv, q_dot = S(q) v with W S = 0               (2.7)
//   InputMap(p, q)                B(q), generalized force of a unit input torque
//
// Equations (2.4): M q_ddot + C(q, q_dot) q_dot + dV/dq + dR/dq_dot = B tau + W^T lambda.
// With q_dot = S v and q_ddot = S v_dot + S_dot v, premultiplying by S^T removes lambda
// (S^T W^T = 0) and gives the reduced equations (2.8)-(2.9) in Maggi's form
//   (S^T M S) v_dot = S^T (f - M S_dot v),   f = B tau - C q_dot - dV/dq - dR/dq_dot,
// and then lambda from the constraint rows: W^T lambda = M q_ddot - f (least squares in W^T).
// The Coriolis term uses the Christoffel identity C q_dot = M_dot q_dot - 1/2 d/dq (q_dot^T M q_dot).
// All derivatives (dM/dq, dV/dq, dS/dq, dR/dq_dot) come from forward-mode AutoDiff with a
// fixed-size derivative vector: nothing here allocates.
#pragma once

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

namespace sleigh::models {

template <class T, int N>
using Vec = Eigen::Matrix<T, N, 1>;
template <class T, int R, int C>
using Mat = Eigen::Matrix<T, R, C>;

template <class System>
class Engine {
 public:
  static constexpr int kNq = System::kNq;
  static constexpr int kNv = System::kNv;
  static constexpr int kNc = kNq - kNv;  // number of constraints
  using Params = typename System::Params;
  using Gradient = Vec<double, kNq>;
  using AD = Eigen::AutoDiffScalar<Gradient>;

  struct Output {
    Vec<double, kNq> q_dot;
    Vec<double, kNv> v_dot;
    Vec<double, kNc> lambda;
  };

  static void Evaluate(const Params& p, const Vec<double, kNq>& q, const Vec<double, kNv>& v,
                       double tau, Output* out) {
    // AutoDiff over q: one pass yields M, S, W and V with their partial derivatives.
    Vec<AD, kNq> q_ad;
    for (int i = 0; i < kNq; ++i) q_ad(i) = AD(q(i), Gradient::Unit(i));
    const Mat<AD, kNq, kNq> M_ad = System::template MassMatrix<AD>(p, q_ad);
    const Mat<AD, kNq, kNv> S_ad = System::template KinematicMap<AD>(p, q_ad);
    const AD V_ad = System::template Potential<AD>(p, q_ad);

    Mat<double, kNq, kNq> M;
    Mat<double, kNq, kNv> S;
    for (int j = 0; j < kNq; ++j) {
      for (int k = 0; k < kNq; ++k) M(j, k) = M_ad(j, k).value();
      for (int k = 0; k < kNv; ++k) S(j, k) = S_ad(j, k).value();
    }
    const Vec<double, kNq> q_dot = S * v;

    // M_dot = sum_i dM/dq_i q_dot_i; S_dot likewise.
    // coriolis_i = (M_dot q_dot)_i - 1/2 q_dot^T (dM/dq_i) q_dot.
    Mat<double, kNq, kNq> M_dot;
    Mat<double, kNq, kNv> S_dot;
    Vec<double, kNq> half_grad_T;  // 1/2 d/dq (q_dot^T M q_dot) at fixed q_dot
    half_grad_T.setZero();
    for (int j = 0; j < kNq; ++j) {
      for (int k = 0; k < kNq; ++k) {
        const Gradient& dM = M_ad(j, k).derivatives();
        M_dot(j, k) = dM.dot(q_dot);
        half_grad_T += 0.5 * q_dot(j) * q_dot(k) * dM;
      }
      for (int k = 0; k < kNv; ++k) S_dot(j, k) = S_ad(j, k).derivatives().dot(q_dot);
    }
    const Vec<double, kNq> coriolis = M_dot * q_dot - half_grad_T;
    const Vec<double, kNq> dV_dq = V_ad.derivatives();

    // AutoDiff over q_dot for the dissipation force dR/dq_dot.
    Vec<AD, kNq> q_const, q_dot_ad;
    for (int i = 0; i < kNq; ++i) {
      q_const(i) = AD(q(i), Gradient::Zero());
      q_dot_ad(i) = AD(q_dot(i), Gradient::Unit(i));
    }
    const Vec<double, kNq> dR_dq_dot =
        System::template Rayleigh<AD>(p, q_const, q_dot_ad).derivatives();

    const Vec<double, kNq> B = System::InputMap(p, q);
    const Vec<double, kNq> f = B * tau - coriolis - dV_dq - dR_dq_dot;

    // Reduced equations (2.9): (S^T M S) v_dot = S^T (f - M S_dot v).
    const Mat<double, kNv, kNv> M_reduced = S.transpose() * M * S;
    const Vec<double, kNv> rhs = S.transpose() * (f - M * (S_dot * v));
    out->v_dot = M_reduced.ldlt().solve(rhs);
    out->q_dot = q_dot;

    // Constraint force (2.5): W^T lambda = M q_ddot - f.
    const Vec<double, kNq> q_ddot = S * out->v_dot + S_dot * v;
    const Mat<double, kNc, kNq> W = System::template Constraint<double>(p, q);
    const Vec<double, kNq> residual = M * q_ddot - f;
    out->lambda = (W * W.transpose()).ldlt().solve(W * residual);
  }
};

}  // namespace sleigh::models
