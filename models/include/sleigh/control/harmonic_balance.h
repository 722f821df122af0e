// Harmonic balance for the viscous sleigh (3.1)-(3.2): the limit cycle a periodic torque
// produces, the torque that produces a desired average speed, and Chapter 4's tracking plan.
//
// Chapter 3, tau = A sin(Omega t). Ansatz (3.4)-(3.5):
//   u = u_c + A_u sin 2 Omega t + B_u cos 2 Omega t,   omega = A_w sin Omega t + B_w cos Omega t.
// Balancing harmonics gives (3.6a-e) (alpha = I + m b^2); the text's equations are right (its
// lead-in cites (5.5)-(5.7) for (3.1)-(3.2) and mistypes du/dt's cos term, see DESIGN.md):
//   0 = m b (A_w^2 + B_w^2) - 2 c u_c                                      (3.6a)
//   -4 m Omega B_u = 2 m b A_w B_w - 2 c A_u                               (3.6b)
//   4 m Omega A_u = m b (B_w^2 - A_w^2) - 2 c B_u                          (3.6c)
//   -2 alpha Omega B_w = m b (A_w B_u - A_u B_w - 2 A_w u_c) + 2 A          (3.6d)
//   2 alpha Omega A_w = -m b (A_u A_w + B_u B_w + 2 B_w u_c)                (3.6e)
//
// Average speed (3.10) under the ansatz. With the mean heading set to 0,
//   theta(t) = (B_w sin Omega t - A_w cos Omega t) / Omega = beta sin(Omega t - psi),
//   beta = C_w / Omega, C_w = sqrt(A_w^2 + B_w^2), cos psi = B_w / C_w, sin psi = A_w / C_w.
// The omega b sin(theta) term of (3.10) integrates to zero (it is d/dt of -b cos theta). By
// Jacobi-Anger, cos(beta sin phi) = J0(beta) + 2 J2(beta) cos 2phi + 2 J4(beta) cos 4phi + ...,
// and u carries only the harmonic 2 Omega t = 2 phi + 2 psi, so exactly (no further truncation):
//   v_bar = <u cos theta> = u_c J0(beta) + J2(beta) (A_u sin 2psi + B_u cos 2psi)
//         = u_c J0(beta) + J2(beta) (2 A_u A_w B_w + B_u (B_w^2 - A_w^2)) / C_w^2.
// <u sin theta> vanishes (odd Bessel orders meet only even harmonics), so the mean velocity
// points along the mean heading. The speed inverse of section 3.3 solves (3.6) plus
// v_bar(cycle) = v_target for the six unknowns (u_c, A_u, B_u, A_w, B_w, A).
//
// Chapter 4, tau = tau0 + A cos(Omega t) + K sin(theta - theta_r) (4.4), ansatz (4.5)-(4.6)
// with harmonics 0, 1, 2 in both u and omega and a given mean rate omega0 (0 on a line, v/R on
// a circle). theta from (4.7), whose constant term we take as +(2 A_w1 + A_w2)/(2 Omega) (the
// text prints -(...); only + makes theta(0) = theta_r(0), the convention (4.7) encodes). The
// sine is expanded to third order as in the text (or kept exact on request). The 10 harmonic
// balance equations (constant, sin/cos Omega t, sin/cos 2 Omega t of both equations) are
// formed by projecting the residuals onto each harmonic with a 64-point rule, exact for the
// cubic expansion; the 11th equation is the chord speed (4.8) over the period from t = 0,
// integrated with Simpson's rule. Unknowns: (u0, A_u1, B_u1, A_u2, B_u2, A_w1, B_w1, A_w2,
// B_w2, tau0, A).
//
// Every solve uses KINSOL with an AutoDiff Jacobian, validates its inputs, and reports
// iterations, the residual max-norm and why it failed instead of returning garbage.
#pragma once

#include <array>
#include <string>

#include "sleigh/models/viscous.h"

namespace sleigh::control {

struct SolveReport {
  bool converged = false;
  int iterations = 0;     // Newton iterations of the final solve (continuation included)
  double residual = 0.0;  // max-norm of the equations at the answer
  std::string message;    // why it failed; empty on success
};

// (3.4)-(3.5).
struct SinCycle {
  double u_c = 0.0, A_u = 0.0, B_u = 0.0, A_w = 0.0, B_w = 0.0;
  double C_u() const;  // sqrt(A_u^2 + B_u^2)
  double C_w() const;  // sqrt(A_w^2 + B_w^2)
};

struct ForwardSolution {
  SinCycle cycle;
  SolveReport report;
};

// The limit cycle of tau = A sin(Omega t), (3.6a-e). Throws ParameterError for bad inputs
// (Omega <= 0, non-finite A); a failed solve is reported, not thrown.
// `warm`: a nearby solution to start Newton from (falls back to the cold path if it fails).
ForwardSolution SolveForward(const models::ViscousParams& p, double A, double Omega,
                             const SinCycle* warm = nullptr);

// (3.6a-e) residuals for z = (u_c, A_u, B_u, A_w, B_w), exposed for tests.
std::array<double, 5> ForwardResiduals(const models::ViscousParams& p, double A, double Omega,
                                       const SinCycle& cycle);

// v_bar of (3.10) under the ansatz (closed form above).
double AverageSpeed(const SinCycle& cycle, double Omega);

struct SpeedSolution {
  SinCycle cycle;
  double A = 0.0;  // [N m] amplitude of tau = A sin(Omega t)
  SolveReport report;
};

// Section 3.3: the amplitude giving average speed v_bar at frequency Omega, on the efficient
// branch (speed increasing with A). Throws ParameterError for v_bar <= 0 or Omega <= 0;
// reports failure when v_bar is beyond the branch's largest speed.
SpeedSolution SolveSpeed(const models::ViscousParams& p, double v_bar, double Omega,
                         const SpeedSolution* warm = nullptr);

// Chapter 4 ansatz (4.5)-(4.6).
struct CosCycle {
  double u0 = 0.0, A_u1 = 0.0, B_u1 = 0.0, A_u2 = 0.0, B_u2 = 0.0;
  double omega0 = 0.0, A_w1 = 0.0, B_w1 = 0.0, A_w2 = 0.0, B_w2 = 0.0;
  double u(double t, double Omega) const;
  double omega(double t, double Omega) const;
  // theta(t) - theta(0) = omega0 t + osc(t) - osc(0), (4.7).
  double Heading(double t, double Omega) const;
};

enum class SineExpansion { kCubic, kExact };

// Where the mean of theta - theta_r sits in the plan. The text's (4.7) pins theta(0) =
// theta_r(0), which makes the mean error -osc(0) (nonzero), so its plan needs tau0 != 0 even on
// a line and a closed loop following it settles with that mean heading error. kMeanOffset
// prescribes the mean error instead (0: heading on average equal to the reference; on a
// circle the pursuit's lag, see path_follower.h), which gives tau0 = 0 on a line.
struct HeadingPhase {
  bool dissertation = true;  // (4.7): theta(0) = theta_r(0)
  double mean_offset = 0.0;  // [rad] mean of theta - theta_r when !dissertation
  static HeadingPhase Dissertation() { return {true, 0.0}; }
  static HeadingPhase MeanOffset(double offset) { return {false, offset}; }
};

struct TrackingPlan {
  CosCycle cycle;
  double tau0 = 0.0, A = 0.0;  // tau = tau0 + A cos(Omega t) + K sin(theta - theta_r)
  double v_bar = 0.0, Omega = 0.0, K = 0.0;
  HeadingPhase phase;
  SolveReport report;
  // theta(t) - theta_r(t) on the planned cycle.
  double HeadingError(double t) const;
};

// Chapter 4's 11 equations for average speed v_bar (chord speed (4.8)) with mean turn rate
// omega0. Throws ParameterError for v_bar <= 0, Omega <= 0 or non-finite K/omega0.
TrackingPlan SolveTracking(const models::ViscousParams& p, double v_bar, double Omega, double K,
                           double omega0, SineExpansion sine = SineExpansion::kCubic,
                           HeadingPhase phase = HeadingPhase::Dissertation(),
                           const TrackingPlan* warm = nullptr);

// The chord speed (4.8) of the planned cycle, from t2 = 0 (the planner's 11th equation).
double ChordSpeed(const models::ViscousParams& p, const CosCycle& cycle, double Omega);

}  // namespace sleigh::control
