// The Chaplygin sleigh with a passive unbalanced rotor, Ch. 5 of the dissertation, (5.1)-(5.8).
// Unactuated and energy conserving; the dynamics on a level set of energy are chaotic.
//
// Bodies. The sleigh (mass m_c, moment of inertia I_c about its centre C) touches the ground at
// P = C - b X_b, where the runner cannot slip sideways. A rotor (mass m_r, moment of inertia I_r
// about its own centre of mass) is hinged at C and turns freely; its centre of mass is at distance
// a from C in the direction of its absolute angle beta: C + a (cos beta, sin beta). m = m_c + m_r.
// Lagrangian (5.1):
//   L = 1/2 m (x_dot^2 + y_dot^2) + m_r a beta_dot (y_dot cos beta - x_dot sin beta)
//       + 1/2 I_c theta_dot^2 + 1/2 (I_r + m_r a^2) beta_dot^2.
//
// Coordinates q = (x, y, theta, delta): (x, y) = C, theta the heading of X_b, delta = theta - beta
// (the text's delta; the rotor points along (cos delta, -sin delta) in the body frame).
// Reduced velocities v = (u, Omega, omega): u the longitudinal velocity of X_b (the same at C and
// P), Omega = theta_dot, omega = beta_dot the rotor's absolute rate; so delta_dot = Omega - omega.
// Constraint (no lateral slip at P): W q_dot = [-sin th, cos th, -b, 0] q_dot = 0. Kinematic map:
//   x_dot = u cos th - b Omega sin th,  y_dot = u sin th + b Omega cos th,
//   theta_dot = Omega,  delta_dot = Omega - omega.
//
// Reduced equations (closed form), with d = delta:
//   I(d) v_dot = g,
//   I(d) = [[m, 0, m_r a sin d], [0, I_c + m b^2, m_r a b cos d],
//           [m_r a sin d, m_r a b cos d, I_r + m_r a^2]]                         (5.3), as printed
//   g1 = m b Omega^2 + m_r a omega^2 cos d
//   g2 = -m b u Omega - m_r a b omega^2 sin d
//   g3 = m_r a (b Omega^2 sin d - u Omega cos d).
// The printed right-hand side (5.2) is wrong: it has m_c where m stands in g1 and g2, and
// g3 = -m_r a u omega cos d; it does not conserve the kinetic energy of (5.1) (the test evaluates
// its dE/dt != 0). The g above follows from (5.1): g1 is the X_b component of the total momentum
// balance, g2 the lateral balance times b plus the theta equation (Maggi's form for the column
// Omega of S), g3 the beta equation. It equals the generic engine on random states.
// I(d) is the locked inertia: T = 1/2 v^T I(d) v. It is positive definite for every d iff
// m > 0, I_c + m b^2 > 0 and I_r + m_r m_c a^2 / m > 0 (Schur complement, worst case sin^2 d = 1),
// which Validate checks.
// Constraint force lambda (force lambda Y_b at P, generalised force W^T lambda): the lateral
// component of the rate of the total linear momentum p,
//   lambda = m b Omega_dot + m_r a (omega_dot cos d - omega (Omega - omega) sin d)
//            + Omega (m u + m_r a omega sin d).
// Energy E = T = 1/2 v^T I(d) v (no potential, no dissipation, no input) is conserved.
//
// Scaled parameters (5.4)-(5.8): eps = m_r/m = a/b (5.4), and K. The text defines
// K^2 = 1 + I_r/(m b^2); with that reading (5.6)-(5.7) do not follow from (5.1). They do follow
// (the test checks (5.6)-(5.7) against our closed form on random states) if
//   K^2 = 1 + I_c/(m b^2)   and   I_r = (K^2 - 1 + eps) m_r a^2,
// which is the reading implemented here: the scaled set (eps, K, m, b) gives
//   m_r = eps m, m_c = (1 - eps) m, a = eps b,
//   I_c = (K^2 - 1) m b^2, I_r = (K^2 - 1 + eps) m_r a^2.
// (5.5), the printed u_dot, is not consistent with (5.1) either (at delta = 0 its omega^2 term is
// O(eps), the true one eps^2 b omega^2); we do not use it.
// Either set may be given (ModelInfo::scaled_params); "b" belongs to both and goes with the set
// the other names select; mixing m_c, I_c, m_r, I_r, a with eps, K, m is an error.
//
// Defaults: eps = 0.1, m = 1, b = 1 and K^2 = 1 + eps, i.e. m_c = 0.9, m_r = 0.1, a = 0.1,
// I_c = 0.1, I_r = 2e-4. The text's perturbation analysis needs K^2 - 1 = O(eps) but does not
// give K. With K^2 = 1.1, u_0 = b K Omega(0) and omega_0 = 1, (5.25) gives the phase
// atan(omega_0 b K^2 / u_0) = 0.4697 pi and the amplitude 0.905 (text: 0.4705 pi and 0.892).
// Default initial state = Fig. 5.2: u = 0, Omega = 0.1, omega = 1, delta = 0. Its energy with
// these parameters is E = 0.0071 (0.0055 from Omega, 0.0006 from omega, 0.001 cross term); the
// caption says E = 0.1127, which we do not reproduce. With eps = 0.1, m = b = 1 it would need
// 0.005 I_c + 0.5 I_r = 0.106 (e.g. I_r = 0.21 m b^2), i.e. K^2 - 1 = O(1) under either reading
// of K, against the text's own K^2 - 1 = O(eps). We did not tune parameters to hit it.
#pragma once

#include <cmath>

#include "sleigh/models/planar_body.h"
#include "sleigh/models/system_model.h"

namespace sleigh::models {

struct PassiveRotorParams {
  double m_c = 0.9;   // [kg] mass of the sleigh body
  double I_c = 0.1;   // [kg m^2] moment of inertia of the body about C
  double m_r = 0.1;   // [kg] mass of the rotor
  double I_r = 2e-4;  // [kg m^2] moment of inertia of the rotor about its own centre of mass
  double a = 0.1;     // [m] distance from the hinge C to the rotor's centre of mass
  double b = 1.0;     // [m] distance from the contact point P forward to C
};

// The scaled set of (5.4)-(5.8), see the header comment for the reading of K.
struct PassiveRotorScaledParams {
  double eps = 0.1;                        // [1] m_r/m = a/b
  double K = 1.0488088481701515469914535;  // [1] K^2 = 1 + I_c/(m b^2); default K^2 = 1 + eps
  double m = 1.0;                          // [kg] total mass m_c + m_r
  double b = 1.0;                          // [m] distance from P to C
};

struct PassiveRotorSystem {
  using Params = PassiveRotorParams;
  using ScaledParams = PassiveRotorScaledParams;
  static constexpr int kNq = 4;
  static constexpr int kNv = 3;
  static constexpr bool kHasClosedForm = true;

  static const ParamTable<Params>& Table();
  static const ParamTable<ScaledParams>& ScaledTable();
  static const ModelInfo& Info();
  static void Validate(const Params& p);
  static void ValidateScaled(const ScaledParams& s);
  static Params FromScaled(const ScaledParams& s);
  static bool ReplacedByScaled(const std::string& name);

  template <class T>
  static Mat<T, 4, 4> MassMatrix(const Params& p, const Vec<T, 4>& q) {
    using std::cos;
    using std::sin;
    const T beta = q(2) - q(3);
    const T sb = sin(beta), cb = cos(beta);
    Mat<T, 4, 4> M = Mat<T, 4, 4>::Zero();
    // sleigh body: centre of mass at C = (x, y), angle theta
    Mat<T, 2, 4> Jc;
    Jc << T(1.0), T(0.0), T(0.0), T(0.0),  //
        T(0.0), T(1.0), T(0.0), T(0.0);
    Mat<T, 1, 4> Wc;
    Wc << T(0.0), T(0.0), T(1.0), T(0.0);
    AddPlanarBody<T, 4>(p.m_c, p.I_c, Jc, Wc, &M);
    // rotor: centre of mass at C + a (cos beta, sin beta), beta = theta - delta
    Mat<T, 2, 4> Jr;
    Jr << T(1.0), T(0.0), -p.a * sb, p.a * sb,  //
        T(0.0), T(1.0), p.a * cb, -p.a * cb;
    Mat<T, 1, 4> Wr;
    Wr << T(0.0), T(0.0), T(1.0), T(-1.0);
    AddPlanarBody<T, 4>(p.m_r, p.I_r, Jr, Wr, &M);
    return M;
  }
  template <class T>
  static T Potential(const Params&, const Vec<T, 4>&) {
    return T(0.0);
  }
  template <class T>
  static Mat<T, 1, 4> Constraint(const Params& p, const Vec<T, 4>& q) {
    return WheelConstraint(q, p.b);  // P = C - b X_b
  }
  template <class T>
  static Mat<T, 4, 3> KinematicMap(const Params& p, const Vec<T, 4>& q) {
    Mat<T, 4, 3> S = WheelKinematicMap(q, p.b);
    S(3, 1) = T(1.0);  // delta_dot = Omega - omega
    S(3, 2) = T(-1.0);
    return S;
  }
  template <class T>
  static T Rayleigh(const Params&, const Vec<T, 4>&, const Vec<T, 4>&) {
    return T(0.0);
  }
  static Vec<double, 4> InputMap(const Params&, const Vec<double, 4>&) {
    return Vec<double, 4>::Zero();
  }

  // I(delta) and g of the header comment for any scalar type: double for ClosedForm, AutoDiff
  // over (x, tau) for the closed form's own Jacobian (closed_form_jacobian.h; ~0.5 us against
  // ~50 us through the engine's nested AutoDiff, one per right-hand side of the Lyapunov
  // spectrum's variational equations). No input: tau does not appear.
  template <class T>
  static void ReducedTerms(const Params& p, const Vec<T, 4>& q, const Vec<T, 3>& v,
                           const T& /*tau*/, Mat<T, 3, 3>* I, Vec<T, 3>* g) {
    using std::cos;
    using std::sin;
    const double m = p.m_c + p.m_r, ra = p.m_r * p.a;
    const T sd = sin(q(3)), cd = cos(q(3));
    const T &u = v(0), &Om = v(1), &om = v(2);
    *I << T(m), T(0.0), ra * sd,                          //
        T(0.0), T(p.I_c + m * p.b * p.b), ra * p.b * cd,  //
        ra * sd, ra * p.b * cd, T(p.I_r + ra * p.a);
    *g << m * p.b * Om * Om + ra * om * om * cd,      //
        -m * p.b * u * Om - ra * p.b * om * om * sd,  //
        ra * (p.b * Om * Om * sd - u * Om * cd);
  }

  // I(delta) v_dot = g of the header comment, solved with a fixed-size LDL^T; lambda from the
  // lateral momentum balance.
  static void ClosedForm(const Params& p, const Vec<double, 4>& q, const Vec<double, 3>& v,
                         double tau, Vec<double, 3>* v_dot, double* lambda) {
    const double sd = std::sin(q(3)), cd = std::cos(q(3));
    const double u = v(0), Om = v(1), om = v(2);
    const double ra = p.m_r * p.a, m = p.m_c + p.m_r;
    Mat<double, 3, 3> I;
    Vec<double, 3> g;
    ReducedTerms<double>(p, q, v, tau, &I, &g);
    *v_dot = I.ldlt().solve(g);
    *lambda = m * p.b * (*v_dot)(1) + ra * ((*v_dot)(2) * cd - om * (Om - om) * sd) +
              Om * (m * u + ra * om * sd);
  }

  // Fig. 5.2: u = 0, Omega = 0.1, omega = 1, delta = 0.
  static Vec<double, 7> DefaultInitialState(const Params&) {
    Vec<double, 7> x0 = Vec<double, 7>::Zero();
    x0(5) = 0.1;
    x0(6) = 1.0;
    return x0;
  }
};

// Instantiated once, in passive_rotor.cc (the AutoDiff Jacobian is heavy to compile).
extern template class SystemModel<PassiveRotorSystem>;

}  // namespace sleigh::models
