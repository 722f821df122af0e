// Lyapunov spectrum by Benettin's method (the text's [23]; Ch. 5's four exponents, Fig. 5.9).
//
// Variational equations. Beside the flow x_dot = f(x) the k tangent vectors Y = [y_1 .. y_k]
// (m x k) of the m coordinates c of a closed subsystem evolve by
//   Y_dot = J_cc(x) Y,   J_cc = (d f_c / d x_c),
// J from AutoDiff (for a model: Model::StateJacobian, the closed form's AutoDiff where the model
// templates it, as passive_rotor does, else the engine's nested AutoDiff; never finite
// differences). After a transient (discarded, the text: 1e4 s) every Delta t the
// tangent vectors are re-orthonormalised, Y = Q R (Householder, R_jj made positive), Y <- Q,
// and after N steps of total time T = N Delta t
//   lambda_j = (1/T) sum_steps log R_jj          [1/s], j = 1..k,
// in the order the method produces them (descending once converged). The running estimates
// are recorded every record_interval for the convergence plot. Choose Delta t with
// |lambda_k| Delta t of order 1 or less: CVODE's absolute tolerance is relative to the
// shrinking vectors, so a vector that contracts by e^-14 in a step loses 6 digits.
// The text integrated "at intervals of 0.01 s" (Sec. 5.3); the result does not depend on Delta t
// beyond that accuracy limit, and a longer one costs fewer integrator restarts.
//
// The sum rule (Liouville). prod_j R_jj over all m exponents is |det| of the tangent map, and
// det Y(t) = det Y(0) exp(int tr J_cc dt), so
//   sum_j lambda_j = <tr J_cc> = (1/T) int tr J_cc dt,
// the mean divergence along the orbit. It is integrated beside the flow and returned, as an
// independent check of the bookkeeping (they agree to the integration error). Energy
// conservation does NOT make the sum zero for these nonholonomic systems: their reduced flows
// do not preserve phase volume (the text says so of (5.5)-(5.8) in Sec. 5.3; the Chaplygin
// sleigh's sum is -m b u / (J + m b^2) on its limit line). What energy conservation gives is
// two zero exponents on a bounded orbit: one along the flow, one across the energy levels
// (a perturbation of E stays a constant perturbation of E).
//
// Subsystem. For a catalogue model the default coordinates are every state but the pose
// (x, y, theta), whose rates do not feed back into the reduced dynamics of these SE(2)-invariant
// sleighs; the closure (J_c,others = 0) is checked at every step. Angles that enter the field
// only through sin/cos (Coordinate::periodic) are wrapped to (-pi, pi] at each Delta t, where
// the integrator restarts anyway (the tangent vectors jump), so their absolute accuracy does
// not degrade as they wind up.
#pragma once

#include <cstdint>
#include <vector>

#include "sleigh/models/model.h"
#include "sleigh/sim/integrator.h"

namespace sleigh::analysis {

// x_dot = f(t, x) with its Jacobian: what Benettin's method needs of a system.
class DifferentiableSystem : public sim::OdeSystem {
 public:
  // jac (size x size, column-major: jac[i + n j] = d f_i / d x_j). Must not throw; false when
  // not finite.
  virtual bool Jacobian(double t, const double* x, double* jac) const = 0;
};

struct LyapunovOptions {
  double transient = 1e4;        // [s] integrated first and discarded
  double duration = 4e4;         // [s] T, the averaging time after the transient
  double qr_interval = 1.0;      // [s] Delta t between re-orthonormalisations
  double record_interval = 0.0;  // [s] convergence samples; 0 = duration / 200
  std::vector<int> coordinates;  // indices c of the subsystem; empty = every state (a model: all
                                 // but the pose x, y, theta)
  std::vector<int> wrapped;      // angles wrapped to (-pi, pi] at each step (a model: its periodic
                                 // coordinates when left empty)
  int count = 0;                 // k exponents (the largest k); 0 = all m
  std::uint32_t seed = 1;        // the initial tangent vectors: a random orthonormal frame
  sim::IntegratorOptions integrator;
};

struct LyapunovResult {
  std::vector<int> coordinates;      // c
  std::vector<double> exponents;     // [1/s] lambda_1..lambda_k
  double sum = 0.0;                  // [1/s] sum of exponents (all m only; else NaN)
  double mean_divergence = 0.0;      // [1/s] (1/T) int tr J_cc dt, the sum rule's other side
  double time = 0.0;                 // [s] T actually averaged
  long steps = 0;                    // QR steps
  std::vector<double> record_times;  // [s] since the transient
  std::vector<std::vector<double>> record_exponents;  // running lambda_j at those times
  std::vector<double> x_end;                          // final state (angles wrapped)
};

// Throws models::ParameterError for bad options (naming the field), std::runtime_error when the
// integration fails or the subsystem is not closed.
LyapunovResult LyapunovSpectrum(const DifferentiableSystem& system, const std::vector<double>& x0,
                                const LyapunovOptions& options);
// A catalogue model, unforced (tau = 0), defaults of the header.
LyapunovResult LyapunovSpectrum(const models::Model& model, const std::vector<double>& x0,
                                const LyapunovOptions& options);

}  // namespace sleigh::analysis
