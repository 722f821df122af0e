// Harmonic balance for the viscous sleigh; the equations are in the header.
#include "sleigh/control/harmonic_balance.h"

#include <cmath>
#include <functional>
#include <vector>

#include "sleigh/sim/newton.h"

namespace sleigh::control {
namespace {

using models::ParameterError;
constexpr double kPi = 3.14159265358979323846;

// ---- Bessel functions for double and AutoDiff ------------------------------------------------

double BesselJ(int n, double x) { return std::cyl_bessel_j(n, x); }
double BesselJPrime(int n, double x) {
  return n == 0 ? -std::cyl_bessel_j(1, x)
                : 0.5 * (std::cyl_bessel_j(n - 1, x) - std::cyl_bessel_j(n + 1, x));
}
template <class Der>
Eigen::AutoDiffScalar<Der> BesselJ(int n, const Eigen::AutoDiffScalar<Der>& x) {
  return {BesselJ(n, x.value()), Der(BesselJPrime(n, x.value()) * x.derivatives())};
}
// g(beta) = J2(beta) / beta^2, smooth at 0 (series 1/8 - beta^2/96 + beta^4/3072).
double J2OverSquare(double beta) {
  if (std::abs(beta) < 1e-3) return 0.125 - beta * beta / 96.0 + std::pow(beta, 4) / 3072.0;
  return std::cyl_bessel_j(2, beta) / (beta * beta);
}
double J2OverSquarePrime(double beta) {
  if (std::abs(beta) < 1e-3) return -beta / 48.0 + std::pow(beta, 3) / 768.0;
  return (BesselJPrime(2, beta) * beta - 2.0 * std::cyl_bessel_j(2, beta)) / std::pow(beta, 3);
}
double J2OverSquareOf(double beta) { return J2OverSquare(beta); }
template <class Der>
Eigen::AutoDiffScalar<Der> J2OverSquareOf(const Eigen::AutoDiffScalar<Der>& beta) {
  return {J2OverSquare(beta.value()), Der(J2OverSquarePrime(beta.value()) * beta.derivatives())};
}

// ---- Chapter 3 -------------------------------------------------------------------------------

// (3.6a-e) for z = (u_c, A_u, B_u, A_w, B_w).
template <class T>
void Forward(const models::ViscousParams& p, const T& A, double Omega, const T* z, T* r) {
  const T &u_c = z[0], &A_u = z[1], &B_u = z[2], &A_w = z[3], &B_w = z[4];
  const double mb = p.m * p.b, alpha = p.I + p.m * p.b * p.b;
  r[0] = mb * (A_w * A_w + B_w * B_w) - 2.0 * p.c * u_c;
  r[1] = 4.0 * p.m * Omega * B_u + 2.0 * mb * A_w * B_w - 2.0 * p.c * A_u;
  r[2] = -4.0 * p.m * Omega * A_u + mb * (B_w * B_w - A_w * A_w) - 2.0 * p.c * B_u;
  r[3] = 2.0 * alpha * Omega * B_w + mb * (A_w * B_u - A_u * B_w - 2.0 * A_w * u_c) + 2.0 * A;
  r[4] = -2.0 * alpha * Omega * A_w - mb * (A_u * A_w + B_u * B_w + 2.0 * B_w * u_c);
}

// v_bar of (3.10), closed form in the header: u_c J0(beta) + g(beta)/Omega^2 * (...).
template <class T>
T Speed(const T* z, double Omega) {
  using std::sqrt;
  const T &u_c = z[0], &A_u = z[1], &B_u = z[2], &A_w = z[3], &B_w = z[4];
  const T beta = sqrt(A_w * A_w + B_w * B_w + 1e-300) / Omega;
  const T mixed = 2.0 * A_u * A_w * B_w + B_u * (B_w * B_w - A_w * A_w);
  return u_c * BesselJ(0, beta) + J2OverSquareOf(beta) * mixed / (Omega * Omega);
}

// Small-amplitude guess: omega from the linear response of alpha w_dot + m b u_c w = A sin,
// u_c = m b C_w^2 / (2c) iterated, then A_u, B_u from the linear (3.6b, c).
SinCycle LinearGuess(const models::ViscousParams& p, double A, double Omega) {
  const double mb = p.m * p.b, alpha = p.I + p.m * p.b * p.b;
  SinCycle g;
  for (int k = 0; k < 50; ++k) {
    const double damping = mb * g.u_c;
    const double det = damping * damping + alpha * alpha * Omega * Omega;
    g.A_w = A * damping / det;
    g.B_w = -A * alpha * Omega / det;
    const double next = p.c > 0.0 ? mb * (g.A_w * g.A_w + g.B_w * g.B_w) / (2.0 * p.c) : 0.0;
    if (std::abs(next - g.u_c) < 1e-14) break;
    g.u_c = 0.5 * (g.u_c + next);
  }
  // -4 m W B_u + 2 c A_u = 2 mb A_w B_w ;  4 m W A_u + 2 c B_u = mb (B_w^2 - A_w^2)
  const double a11 = 2.0 * p.c, a12 = -4.0 * p.m * Omega, a21 = 4.0 * p.m * Omega, a22 = 2.0 * p.c;
  const double r1 = 2.0 * mb * g.A_w * g.B_w, r2 = mb * (g.B_w * g.B_w - g.A_w * g.A_w);
  const double det = a11 * a22 - a12 * a21;
  g.A_u = (r1 * a22 - a12 * r2) / det;
  g.B_u = (a11 * r2 - a21 * r1) / det;
  return g;
}

std::vector<double> ToVector(const SinCycle& c) { return {c.u_c, c.A_u, c.B_u, c.A_w, c.B_w}; }
SinCycle ToSinCycle(const double* z) { return {z[0], z[1], z[2], z[3], z[4]}; }

void Fill(SolveReport* report, const sim::NewtonResult& r, int extra_iterations) {
  report->converged = r.converged;
  report->iterations = r.iterations + extra_iterations;
  report->residual = r.residual_norm;
  report->message = r.converged ? "" : r.reason;
}

void ValidateParams(const models::ViscousParams& p) { models::ViscousSystem::Validate(p); }

// ---- Chapter 4 -------------------------------------------------------------------------------

constexpr int kProjectionPoints = 64;  // exact for trigonometric polynomials up to degree 63
constexpr int kSpeedIntervals = 256;   // Simpson, even

// z = (u0, A_u1, B_u1, A_u2, B_u2, A_w1, B_w1, A_w2, B_w2, tau0, A).
struct Ch4Problem {
  models::ViscousParams p;
  double v_bar, Omega, K, omega0;
  SineExpansion sine;
  HeadingPhase phase;
};

template <class T>
struct Ch4Cycle {
  T u0, Au1, Bu1, Au2, Bu2, Aw1, Bw1, Aw2, Bw2;
  double omega0;
  T osc(double s1, double c1, double s2, double c2, double W) const {
    return -Aw1 / W * c1 + Bw1 / W * s1 - Aw2 / (2.0 * W) * c2 + Bw2 / (2.0 * W) * s2;
  }
};

template <class T>
Ch4Cycle<T> Unpack(const T* z, double omega0) {
  return {z[0], z[1], z[2], z[3], z[4], z[5], z[6], z[7], z[8], omega0};
}

// Chord speed (4.8) over [0, T] for the ansatz, theta(0) = 0.
template <class T>
T ChordSpeedOf(const models::ViscousParams& p, const Ch4Cycle<T>& c, double W) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const double period = 2.0 * kPi / W, h = period / kSpeedIntervals;
  const T osc0 = c.osc(0.0, 1.0, 0.0, 1.0, W);
  T dx = T(0.0), dy = T(0.0);
  for (int j = 0; j <= kSpeedIntervals; ++j) {
    const double t = j * h;
    const double s1 = std::sin(W * t), c1 = std::cos(W * t);
    const double s2 = std::sin(2 * W * t), c2 = std::cos(2 * W * t);
    const T u = c.u0 + c.Au1 * s1 + c.Bu1 * c1 + c.Au2 * s2 + c.Bu2 * c2;
    const T w = c.omega0 + c.Aw1 * s1 + c.Bw1 * c1 + c.Aw2 * s2 + c.Bw2 * c2;
    const T theta = c.omega0 * t + c.osc(s1, c1, s2, c2, W) - osc0;
    const double weight = (j == 0 || j == kSpeedIntervals) ? 1.0 : (j % 2 == 1 ? 4.0 : 2.0);
    dx += weight * (u * cos(theta) - p.b * w * sin(theta));
    dy += weight * (u * sin(theta) + p.b * w * cos(theta));
  }
  dx *= h / 3.0;
  dy *= h / 3.0;
  return sqrt(dx * dx + dy * dy) / period;
}

template <class T>
bool Ch4Residuals(const Ch4Problem& pr, const T* z, T* r) {
  using std::sin;
  const auto& p = pr.p;
  const double W = pr.Omega, mb = p.m * p.b, alpha = p.I + p.m * p.b * p.b;
  const Ch4Cycle<T> c = Unpack(z, pr.omega0);
  const T &tau0 = z[9], &A = z[10];
  const T osc0 = c.osc(0.0, 1.0, 0.0, 1.0, W);
  for (int i = 0; i < 10; ++i) r[i] = T(0.0);
  for (int j = 0; j < kProjectionPoints; ++j) {
    const double phase = 2.0 * kPi * j / kProjectionPoints;
    const double s1 = std::sin(phase), c1 = std::cos(phase);
    const double s2 = std::sin(2 * phase), c2 = std::cos(2 * phase);
    const T u = c.u0 + c.Au1 * s1 + c.Bu1 * c1 + c.Au2 * s2 + c.Bu2 * c2;
    const T u_dot = W * (c.Au1 * c1 - c.Bu1 * s1) + 2.0 * W * (c.Au2 * c2 - c.Bu2 * s2);
    const T w = c.omega0 + c.Aw1 * s1 + c.Bw1 * c1 + c.Aw2 * s2 + c.Bw2 * c2;
    const T w_dot = W * (c.Aw1 * c1 - c.Bw1 * s1) + 2.0 * W * (c.Aw2 * c2 - c.Bw2 * s2);
    // theta - theta_r: (4.7) with theta(0) = theta_r(0), or a prescribed mean offset.
    const T e = pr.phase.dissertation ? T(c.osc(s1, c1, s2, c2, W) - osc0)
                                      : T(c.osc(s1, c1, s2, c2, W) + pr.phase.mean_offset);
    const T sine = pr.sine == SineExpansion::kCubic ? T(e - e * e * e / 6.0) : T(sin(e));
    const T tau = tau0 + A * c1 + pr.K * sine;
    const T ru = p.m * u_dot - (mb * w * w - p.c * u);  // m x (3.1)
    const T rw = alpha * w_dot - (-mb * u * w + tau);   // alpha x (3.2)
    const double basis[5] = {0.5, s1, c1, s2, c2};      // 2/N sum x basis -> coefficients
    for (int k = 0; k < 5; ++k) {
      r[k] += ru * basis[k];
      r[5 + k] += rw * basis[k];
    }
  }
  for (int i = 0; i < 10; ++i) r[i] *= 2.0 / kProjectionPoints;
  r[10] = ChordSpeedOf(p, c, W) - pr.v_bar;
  return true;
}

void RequireSolvable(double v_bar, double Omega) {
  models::RequirePositive("speed", v_bar);
  models::RequirePositive("Omega", Omega);
}

}  // namespace

double SinCycle::C_u() const { return std::hypot(A_u, B_u); }
double SinCycle::C_w() const { return std::hypot(A_w, B_w); }

std::array<double, 5> ForwardResiduals(const models::ViscousParams& p, double A, double Omega,
                                       const SinCycle& cycle) {
  const std::vector<double> z = ToVector(cycle);
  std::array<double, 5> r{};
  Forward<double>(p, A, Omega, z.data(), r.data());
  return r;
}

double AverageSpeed(const SinCycle& cycle, double Omega) {
  const std::vector<double> z = ToVector(cycle);
  return Speed<double>(z.data(), Omega);
}

sim::NewtonResult NewtonForward(const models::ViscousParams& p, double A, double Omega,
                                std::vector<double>* z) {
  auto fn = sim::WithAutoDiffJacobian<5>([&p, A, Omega](const auto* zz, auto* rr) {
    using T = std::decay_t<decltype(*zz)>;
    Forward<T>(p, T(A), Omega, zz, rr);
    return true;
  });
  return sim::SolveNewton(fn, z, true);
}

sim::NewtonResult NewtonSpeed(const models::ViscousParams& p, double v, double Omega,
                              std::vector<double>* z) {
  auto fn = sim::WithAutoDiffJacobian<6>([&p, v, Omega](const auto* zz, auto* rr) {
    using T = std::decay_t<decltype(*zz)>;
    Forward<T>(p, zz[5], Omega, zz, rr);
    rr[5] = Speed<T>(zz, Omega) - v;
    return true;
  });
  return sim::SolveNewton(fn, z, true);
}

ForwardSolution SolveForward(const models::ViscousParams& p, double A, double Omega,
                             const SinCycle* warm) {
  ValidateParams(p);
  models::RequireFinite("A", A);
  models::RequirePositive("Omega", Omega);
  ForwardSolution out;
  if (warm != nullptr) {
    std::vector<double> z = ToVector(*warm);
    const sim::NewtonResult r = NewtonForward(p, A, Omega, &z);
    if (r.converged) {
      out.cycle = ToSinCycle(z.data());
      Fill(&out.report, r, 0);
      return out;
    }
  }
  // Continuation in the amplitude from the linear response: A/n, 2A/n, ..., A.
  for (int steps : {1, 4, 16}) {
    std::vector<double> z = ToVector(LinearGuess(p, A / steps, Omega));
    sim::NewtonResult r;
    int total = 0;
    for (int k = 1; k <= steps; ++k) {
      r = NewtonForward(p, A * k / steps, Omega, &z);
      total += r.iterations;
      if (!r.converged) break;
    }
    out.cycle = ToSinCycle(z.data());
    Fill(&out.report, r, total - r.iterations);
    if (r.converged) return out;
  }
  out.report.message = "harmonic balance (3.6) did not converge: " + out.report.message;
  return out;
}

SpeedSolution SolveSpeed(const models::ViscousParams& p, double v_bar, double Omega,
                         const SpeedSolution* warm) {
  ValidateParams(p);
  RequireSolvable(v_bar, Omega);
  SpeedSolution out;
  if (warm != nullptr && warm->report.converged) {
    // Accept a warm solution only near the warm amplitude: a far one may sit past the fold.
    std::vector<double> z = ToVector(warm->cycle);
    z.push_back(warm->A);
    const sim::NewtonResult r = NewtonSpeed(p, v_bar, Omega, &z);
    if (r.converged && z[5] > 0.5 * warm->A && z[5] < 2.0 * warm->A) {
      out.cycle = ToSinCycle(z.data());
      out.A = z[5];
      Fill(&out.report, r, 0);
      return out;
    }
  }
  // Follow the efficient branch by continuation in the speed from a slow, nearly linear cycle.
  double v = std::min(v_bar, 0.02);
  double guess_A = 0.0;
  {
    // Small amplitude: v_bar ~ u_c, C_w^2 = 2 c u_c/(m b), A = C_w |m b u_c + i alpha Omega|.
    const double mb = p.m * p.b, alpha = p.I + mb * p.b;
    const double Cw = std::sqrt(2.0 * p.c * v / mb);
    guess_A = Cw * std::hypot(mb * v, alpha * Omega);
  }
  const ForwardSolution start = SolveForward(p, guess_A, Omega);
  if (!start.report.converged) {
    out.report = start.report;
    return out;
  }
  std::vector<double> z = ToVector(start.cycle);
  z.push_back(guess_A);
  double step = v_bar / 8.0, v_done = 0.0, last_A = 0.0;
  int total = 0;
  std::vector<double> z_done;
  bool first = true;
  while (true) {
    std::vector<double> trial = first ? z : z_done;
    const sim::NewtonResult r = NewtonSpeed(p, v, Omega, &trial);
    total += r.iterations;
    // On the efficient branch A grows with the speed; a solution with smaller A than the last
    // accepted one means Newton jumped across the fold of Fig. 3.4.
    const bool accepted = r.converged && trial[5] > 0.0 && (first || trial[5] > last_A);
    if (accepted) {
      first = false;
      z_done = trial;
      v_done = v;
      last_A = trial[5];
      if (v >= v_bar) {
        out.cycle = ToSinCycle(z_done.data());
        out.A = z_done[5];
        Fill(&out.report, r, total - r.iterations);
        return out;
      }
      v = std::min(v_bar, v + step);
    } else {
      step *= 0.5;
      if (first || step < 1e-4 * v_bar) {
        out.report.converged = false;
        out.report.iterations = total;
        out.report.residual = r.residual_norm;
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "speed %.6g m/s is beyond the efficient range at Omega = %.6g rad/s "
                      "(the branch of speed increasing with amplitude ends near %.6g m/s, "
                      "A = %.6g; cf. Fig. 3.4)",
                      v_bar, Omega, v_done, last_A);
        out.report.message = buf;
        if (!z_done.empty()) {
          out.cycle = ToSinCycle(z_done.data());
          out.A = z_done[5];
        }
        return out;
      }
      v = v_done + step;
    }
  }
}

double CosCycle::u(double t, double W) const {
  return u0 + A_u1 * std::sin(W * t) + B_u1 * std::cos(W * t) + A_u2 * std::sin(2 * W * t) +
         B_u2 * std::cos(2 * W * t);
}
double CosCycle::omega(double t, double W) const {
  return omega0 + A_w1 * std::sin(W * t) + B_w1 * std::cos(W * t) + A_w2 * std::sin(2 * W * t) +
         B_w2 * std::cos(2 * W * t);
}
double CosCycle::Heading(double t, double W) const {
  const Ch4Cycle<double> c{u0, A_u1, B_u1, A_u2, B_u2, A_w1, B_w1, A_w2, B_w2, omega0};
  return omega0 * t +
         c.osc(std::sin(W * t), std::cos(W * t), std::sin(2 * W * t), std::cos(2 * W * t), W) -
         c.osc(0.0, 1.0, 0.0, 1.0, W);
}

double TrackingPlan::HeadingError(double t) const {
  const Ch4Cycle<double> c{cycle.u0,   cycle.A_u1, cycle.B_u1, cycle.A_u2, cycle.B_u2,
                           cycle.A_w1, cycle.B_w1, cycle.A_w2, cycle.B_w2, cycle.omega0};
  const double W = Omega;
  const double osc =
      c.osc(std::sin(W * t), std::cos(W * t), std::sin(2 * W * t), std::cos(2 * W * t), W);
  return phase.dissertation ? osc - c.osc(0.0, 1.0, 0.0, 1.0, W) : osc + phase.mean_offset;
}

double ChordSpeed(const models::ViscousParams& p, const CosCycle& cycle, double Omega) {
  const Ch4Cycle<double> c{cycle.u0,   cycle.A_u1, cycle.B_u1, cycle.A_u2, cycle.B_u2,
                           cycle.A_w1, cycle.B_w1, cycle.A_w2, cycle.B_w2, cycle.omega0};
  return ChordSpeedOf(p, c, Omega);
}

TrackingPlan SolveTracking(const models::ViscousParams& p, double v_bar, double Omega, double K,
                           double omega0, SineExpansion sine, HeadingPhase phase,
                           const TrackingPlan* warm) {
  ValidateParams(p);
  RequireSolvable(v_bar, Omega);
  models::RequireFinite("K", K);
  models::RequireFinite("omega0", omega0);
  TrackingPlan plan;
  plan.v_bar = v_bar;
  plan.Omega = Omega;
  plan.K = K;
  plan.phase = phase;
  models::RequireFinite("mean_offset", phase.mean_offset);
  auto newton = [&](const Ch4Problem& problem, std::vector<double>* z) {
    auto fn = sim::WithAutoDiffJacobian<11>(
        [problem](const auto* zz, auto* rr) { return Ch4Residuals(problem, zz, rr); });
    return sim::SolveNewton(fn, z, true);
  };
  auto finish = [&](const std::vector<double>& z, const sim::NewtonResult& r, int extra) {
    plan.cycle = {z[0], z[1], z[2], z[3], z[4], omega0, z[5], z[6], z[7], z[8]};
    plan.tau0 = z[9];
    plan.A = z[10];
    Fill(&plan.report, r, extra);
  };
  if (warm != nullptr && warm->report.converged) {
    const CosCycle& c = warm->cycle;
    std::vector<double> z{c.u0,   c.A_u1, c.B_u1, c.A_u2,     c.B_u2, c.A_w1,
                          c.B_w1, c.A_w2, c.B_w2, warm->tau0, warm->A};
    const sim::NewtonResult r = newton({p, v_bar, Omega, K, omega0, sine, phase}, &z);
    if (r.converged && z[10] > 0.5 * warm->A && z[10] < 2.0 * warm->A) {
      finish(z, r, 0);
      return plan;
    }
  }
  // Start from Chapter 3's speed inverse (K = 0, omega0 = 0), shifted a quarter period so that
  // A sin(Omega t') becomes A cos(Omega t): t' = t + T/4 maps (A_w, B_w) -> (-B_w, A_w) on the
  // first harmonic and (A_u, B_u) -> (-A_u, -B_u) on the second.
  const SpeedSolution start = SolveSpeed(p, v_bar, Omega);
  if (!start.report.converged) {
    plan.report = start.report;
    return plan;
  }
  const SinCycle& s = start.cycle;
  std::vector<double> z{s.u_c, 0.0, 0.0, -s.A_u, -s.B_u, -s.B_w, s.A_w, 0.0, 0.0, 0.0, start.A};
  int total = start.report.iterations;
  sim::NewtonResult r;
  // Continuation in (K, omega0) from (0, 0).
  for (int steps : {1, 4, 16}) {
    std::vector<double> trial = z;
    int iterations = 0;
    bool ok = true;
    for (int k = 1; k <= steps && ok; ++k) {
      const double f = static_cast<double>(k) / steps;
      r = newton(
          {p, v_bar, Omega, K * f, omega0 * f, sine, {phase.dissertation, phase.mean_offset * f}},
          &trial);
      iterations += r.iterations;
      ok = r.converged;
    }
    total += iterations;
    if (ok) {
      z = trial;
      break;
    }
  }
  finish(z, r, total - r.iterations);
  if (!r.converged)
    plan.report.message = "Chapter 4 harmonic balance did not converge: " + plan.report.message;
  return plan;
}

}  // namespace sleigh::control
