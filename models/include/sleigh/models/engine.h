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
// The Coriolis term uses the Christoffel identity C q_dot = M_dot q_dot - 1/2 d/dq (q_dot^T M
// q_dot). All derivatives (dM/dq, dV/dq, dS/dq, dR/dq_dot) come from forward-mode AutoDiff with a
// fixed-size derivative vector: nothing here allocates.
// Analyses (equilibria, continuation, variational equations) need the Jacobian of the reduced
// dynamics themselves: Jacobian() runs the same formation (Reduce) on AutoDiff scalars over
// (q, v, tau), which makes the derivatives of M, V, S inside it nested AutoDiff. No finite
// differences anywhere.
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

  struct Output {
    Vec<double, kNq> q_dot;
    Vec<double, kNv> v_dot;
    Vec<double, kNc> lambda;
  };

  // The terms of (2.9) in the scalar S: double for the integrator, an AutoDiff scalar over the
  // state when the reduced dynamics themselves are differentiated (Jacobian below). The inner
  // derivatives over q use AutoDiffScalar<Vec<S, kNq>>, so for S = AutoDiff this is nested
  // forward AutoDiff (second derivatives of M and V), still fixed-size and allocation-free.
  template <class S>
  struct Terms {
    Mat<S, kNq, kNq> M;      // M(q)
    Mat<S, kNq, kNv> S_dot;  // dS/dt along q_dot
    Vec<S, kNq> q_dot;       // S v
    Vec<S, kNq> f;           // B tau - C q_dot - dV/dq - dR/dq_dot
    Vec<S, kNv> v_dot;       // solution of (2.9)
  };

  template <class S>
  static void Reduce(const Params& p, const Vec<S, kNq>& q, const Vec<S, kNv>& v, const S& tau,
                     Terms<S>* t) {
    using Inner = Eigen::AutoDiffScalar<Vec<S, kNq>>;
    // AutoDiff over q: one pass yields M, S, W and V with their partial derivatives.
    Vec<Inner, kNq> q_ad;
    for (int i = 0; i < kNq; ++i) q_ad(i) = Inner(q(i), Vec<S, kNq>::Unit(i));
    const Mat<Inner, kNq, kNq> M_ad = System::template MassMatrix<Inner>(p, q_ad);
    const Mat<Inner, kNq, kNv> S_ad = System::template KinematicMap<Inner>(p, q_ad);
    const Inner V_ad = System::template Potential<Inner>(p, q_ad);

    Mat<S, kNq, kNv> S_map;
    for (int j = 0; j < kNq; ++j) {
      for (int k = 0; k < kNq; ++k) t->M(j, k) = M_ad(j, k).value();
      for (int k = 0; k < kNv; ++k) S_map(j, k) = S_ad(j, k).value();
    }
    t->q_dot = S_map * v;
    const Vec<S, kNq>& q_dot = t->q_dot;

    // M_dot = sum_i dM/dq_i q_dot_i; S_dot likewise.
    // coriolis_i = (M_dot q_dot)_i - 1/2 q_dot^T (dM/dq_i) q_dot.
    Mat<S, kNq, kNq> M_dot;
    Vec<S, kNq> half_grad_T = Vec<S, kNq>::Zero();  // 1/2 d/dq (q_dot^T M q_dot) at fixed q_dot
    for (int j = 0; j < kNq; ++j) {
      for (int k = 0; k < kNq; ++k) {
        const Vec<S, kNq>& dM = M_ad(j, k).derivatives();
        M_dot(j, k) = dM.dot(q_dot);
        half_grad_T += (0.5 * q_dot(j) * q_dot(k)) * dM;
      }
      for (int k = 0; k < kNv; ++k) t->S_dot(j, k) = S_ad(j, k).derivatives().dot(q_dot);
    }
    const Vec<S, kNq> coriolis = M_dot * q_dot - half_grad_T;
    const Vec<S, kNq> dV_dq = V_ad.derivatives();

    // AutoDiff over q_dot for the dissipation force dR/dq_dot.
    Vec<Inner, kNq> q_const, q_dot_ad;
    for (int i = 0; i < kNq; ++i) {
      q_const(i) = Inner(q(i), Vec<S, kNq>::Zero());
      q_dot_ad(i) = Inner(q_dot(i), Vec<S, kNq>::Unit(i));
    }
    const Vec<S, kNq> dR_dq_dot =
        System::template Rayleigh<Inner>(p, q_const, q_dot_ad).derivatives();

    // B(q) is a constant vector in every catalogue model; InputMap takes plain doubles, so its
    // (zero) derivative with respect to q is not propagated.
    Vec<double, kNq> q_value;
    for (int i = 0; i < kNq; ++i) q_value(i) = ValueOf(q(i));
    const Vec<S, kNq> B = System::InputMap(p, q_value).template cast<S>();
    t->f = B * tau - coriolis - dV_dq - dR_dq_dot;

    // Reduced equations (2.9): (S^T M S) v_dot = S^T (f - M S_dot v).
    const Mat<S, kNv, kNv> M_reduced = S_map.transpose() * t->M * S_map;
    const Vec<S, kNv> rhs = S_map.transpose() * (t->f - t->M * (t->S_dot * v));
    t->v_dot = M_reduced.ldlt().solve(rhs);
  }

  static void Evaluate(const Params& p, const Vec<double, kNq>& q, const Vec<double, kNv>& v,
                       double tau, Output* out) {
    Terms<double> t;
    Reduce<double>(p, q, v, tau, &t);
    out->v_dot = t.v_dot;
    out->q_dot = t.q_dot;

    // Constraint force (2.5): W^T lambda = M q_ddot - f.
    const Mat<double, kNq, kNv> S = System::template KinematicMap<double>(p, q);
    const Vec<double, kNq> q_ddot = S * out->v_dot + t.S_dot * v;
    const Mat<double, kNc, kNq> W = System::template Constraint<double>(p, q);
    const Vec<double, kNq> residual = t.M * q_ddot - t.f;
    out->lambda = (W * W.transpose()).ldlt().solve(W * residual);
  }

  // Jacobian of the state derivative x_dot = (S(q) v, v_dot) with respect to x = (q, v) and tau,
  // by forward AutoDiff over (x, tau) through Reduce (so the derivative of M, V, S inside is
  // nested AutoDiff): dfdx is nx x nx, dfdtau nx. Works on either evaluation path's equations,
  // since the tests hold the closed forms equal to the engine.
  static constexpr int kNx = kNq + kNv;
  using JacobianMatrix = Mat<double, kNx, kNx>;
  static void Jacobian(const Params& p, const Vec<double, kNq>& q, const Vec<double, kNv>& v,
                       double tau, JacobianMatrix* dfdx, Vec<double, kNx>* dfdtau) {
    using D = Vec<double, kNx + 1>;
    using Outer = Eigen::AutoDiffScalar<D>;
    Vec<Outer, kNq> q_ad;
    Vec<Outer, kNv> v_ad;
    for (int i = 0; i < kNq; ++i) q_ad(i) = Outer(q(i), D::Unit(i));
    for (int i = 0; i < kNv; ++i) v_ad(i) = Outer(v(i), D::Unit(kNq + i));
    const Outer tau_ad(tau, D::Unit(kNx));
    Terms<Outer> t;
    Reduce<Outer>(p, q_ad, v_ad, tau_ad, &t);
    for (int i = 0; i < kNx; ++i) {
      const D& d = i < kNq ? t.q_dot(i).derivatives() : t.v_dot(i - kNq).derivatives();
      for (int j = 0; j < kNx; ++j) (*dfdx)(i, j) = d(j);
      (*dfdtau)(i) = d(kNx);
    }
  }

  // Total energy T + V (2.1) and its gradient with respect to x = (q, v), by AutoDiff.
  static double EnergyGradient(const Params& p, const Vec<double, kNq>& q,
                               const Vec<double, kNv>& v, Vec<double, kNx>* gradient) {
    using D = Vec<double, kNx>;
    using Outer = Eigen::AutoDiffScalar<D>;
    Vec<Outer, kNq> q_ad;
    Vec<Outer, kNv> v_ad;
    for (int i = 0; i < kNq; ++i) q_ad(i) = Outer(q(i), D::Unit(i));
    for (int i = 0; i < kNv; ++i) v_ad(i) = Outer(v(i), D::Unit(kNq + i));
    const Vec<Outer, kNq> q_dot = System::template KinematicMap<Outer>(p, q_ad) * v_ad;
    const Outer E = 0.5 * q_dot.dot(System::template MassMatrix<Outer>(p, q_ad) * q_dot) +
                    System::template Potential<Outer>(p, q_ad);
    *gradient = E.derivatives();
    return E.value();
  }

 private:
  static double ValueOf(double x) { return x; }
  template <class D>
  static double ValueOf(const Eigen::AutoDiffScalar<D>& x) {
    return ValueOf(x.value());
  }
};

}  // namespace sleigh::models
