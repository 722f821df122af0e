// Poincare maps of a model's flow, e.g. the text's P_2pi of (5.27) on Sigma_2pi = {delta = 2 n pi}
// and P_pi/2 on Sigma_pi/2 = {delta = n pi / 2} (Ch. 5, Fig. 5.8), and their return times
// (Fig. 5.11).
//
// Section. Sigma = {x : x_i = c + n P, n integer}: one coordinate of x = [q; v] at a value c, taken
// modulo a period P > 0 for an angle (P = 0: the single value c). CVODE's root finding locates
// each crossing on the integrator's own interpolant (time to about 100 unit round-offs of
// max(t, h), the state interpolated to the integration's accuracy). For a periodic section the
// two sheets around x_i, c + n P and c + (n + 1) P, are the root functions
//   g_0 = x_i - (c + n P),   g_1 = x_i - (c + (n + 1) P),
// and the window moves to the crossed sheet's other side at each crossing (a start exactly on
// a sheet is not a crossing; the window then spans the sheets either side of it): monotone
// functions of x_i, so a crossing is seen however
// long CVODE's steps are (a function periodic in x_i, like sin(pi (x_i - c) / P), is not: a
// step longer than a sheet spacing skips its sign changes, as on a uniformly spinning rotor).
// g_1 rising is a crossing upwards, g_0 falling one downwards; the other two sign changes can
// only be the sheet just crossed, seen again at its own root, and are not crossings. P = 0 has
// g_0 = x_i - c alone. A tangency (no sign change) is not a crossing.
//
// Return time t_n - t_(n-1): between successive crossings in the requested direction, the first
// recorded point measured from the last crossing of the transient (NaN if there was none).
// The angle is not wrapped during the integration: its rate is bounded, so CVODE's step-size
// control, set by the other components, keeps its absolute error at the same level (the tests
// check a periodic orbit's return time to 1e-8 s after ~100 turns).
#pragma once

#include <string>
#include <vector>

#include "sleigh/models/model.h"
#include "sleigh/sim/integrator.h"

namespace sleigh::analysis {

enum class Crossing { kIncreasing, kDecreasing, kBoth };

struct Section {
  int coordinate = 0;   // index into x = [q; v]
  double value = 0.0;   // c [unit of the coordinate]
  double period = 0.0;  // P: > 0 for x_i = c (mod P), 0 for the single value c
  Crossing crossing = Crossing::kIncreasing;
};

struct PoincareOptions {
  double transient = 0.0;  // [s] crossings before this time are not recorded
  double t_end = 1000.0;   // [s] the integration ends here (or at max_points)
  long max_points = 0;     // stop after this many recorded points; 0 = run to t_end
  sim::IntegratorOptions integrator;
};

struct PoincarePoint {
  double t = 0.0;            // [s] time of the crossing
  double return_time = 0.0;  // [s] t_n - t_(n-1), NaN for the first crossing ever
  int direction = 0;         // +1 x_i increasing, -1 decreasing
  std::vector<double> x;     // state at the crossing (size nx, angles not wrapped)
};

struct PoincareResult {
  std::vector<PoincarePoint> points;
  double t_end = 0.0;  // [s] where the integration stopped
};

// Throws models::ParameterError for a bad section or options, std::runtime_error when the
// integration fails (with CVODE's reason and the time).
PoincareResult PoincareMap(const models::Model& model, const std::vector<double>& x0,
                           const Section& section, const PoincareOptions& options,
                           sim::TorqueFn torque);
// Unforced (tau = 0).
PoincareResult PoincareMap(const models::Model& model, const std::vector<double>& x0,
                           const Section& section, const PoincareOptions& options);

}  // namespace sleigh::analysis
