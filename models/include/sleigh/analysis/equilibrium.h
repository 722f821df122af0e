// Equilibria and relative equilibria of a catalogue model: fixed points z* of the reduced
// dynamics z_dot = f_z(z; tau) (linearization.h), found with KINSOL from seeds, with the
// Jacobian from the engine's AutoDiff and their eigenvalues and stability.
//
// Two problems:
//  * Isolated fixed points (dissipative models, or a constant torque tau): solve f_z(z) = 0,
//    n equations in z (n = nx - 3).
//  * On an energy level E0 (models that conserve energy): the fixed points form families in E
//    ((6.5): u = sqrt(2 E / m) on the line family of the elastic rotor sleigh), so f_z = 0 is
//    rank deficient. We solve the unfolded square system
//        G(z, s) = [ f_z(z) + s w ;  E(z) - E0 ] = 0,   w = grad E(z_seed) / |grad E(z_seed)|,
//    in (z, s). Because grad E . f_z = 0 identically for a conserving model, a solution has
//    s |grad E . w| = 0, i.e. s = 0 and z a true fixed point on the level (the unfolding of
//    Munoz-Almaraz et al. for conservative systems). For a model that does not conserve energy
//    the solution has s != 0 and is reported as not converged. Stability on the level uses the
//    restriction of D f_z to the level's tangent space (linearization.h) - the text's D f_R.
// Newton's Jacobian: [[D f_z, w], [grad E^T, 0]] from Model::StateJacobian / EnergyGradient.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sleigh/analysis/linearization.h"
#include "sleigh/models/model.h"

namespace sleigh::analysis {

struct EquilibriumProblem {
  double tau = 0.0;              // [N m] constant input (0 for unforced; needs an actuator)
  std::optional<double> energy;  // [J] solve on this energy level (energy-conserving models)
};

struct EquilibriumOptions {
  double residual_tolerance = 1e-11;  // max-norm of the residual at a solution, times
                                      // max(1, max|z|)^2 (f_z is quadratic in the velocities)
  int max_iterations = 60;
  double eigen_tolerance = 1e-9;     // |Re lambda| below this is neutral (linearization.h)
  double distinct_tolerance = 1e-6;  // two solutions closer than this (max-norm) are one
};

struct Equilibrium {
  bool converged = false;
  std::string message;  // why not, when not converged
  int iterations = 0;
  double residual = 0.0;    // max-norm of f_z (and E - E0 on a level)
  std::vector<double> x;    // full state, pose 0, periodic shape angles wrapped to (-pi, pi]
  double energy = 0.0;      // E(x)
  double unfolding = 0.0;   // s (0 at a fixed point on an energy level)
  bool restricted = false;  // spectrum of the restriction to the energy level
  Spectrum spectrum;        // of D f_z, or of its restriction
  Motion motion;            // rest / line / circle
};

// Newton (KINSOL, AutoDiff Jacobian) from one seed (full state, size nx; pose ignored).
// Throws models::ParameterError for a seed of the wrong size, a torque on an unactuated model or
// a torque together with an energy level.
Equilibrium SolveEquilibrium(const models::Model& model, const std::vector<double>& seed,
                             const EquilibriumProblem& problem,
                             const EquilibriumOptions& options = {});

// The distinct converged solutions from many seeds, with the number of seeds that reached each.
struct EquilibriumSet {
  std::vector<Equilibrium> equilibria;
  std::vector<int> seeds_reached;  // per equilibrium
  int failed = 0;                  // seeds that did not converge
};
EquilibriumSet FindEquilibria(const models::Model& model,
                              const std::vector<std::vector<double>>& seeds,
                              const EquilibriumProblem& problem,
                              const EquilibriumOptions& options = {});

// The spectrum at a given state, fixed point or not: a diagnostic for readings of the text that
// evaluate D f_R somewhere else (Ch. 6, case 7 at the printed spring minimum). No Newton; the
// residual reports |f_z| there and `message` says when it is not a fixed point. With an energy
// level, u (the first reduced velocity) is set to the positive root of E(x) = E0 (E is quadratic
// in u; no root throws ParameterError) and the spectrum is that of the chart eliminating u
// (EliminateAlongLevel), the text's (6.6).
Equilibrium LinearizeAt(const models::Model& model, const std::vector<double>& x,
                        const EquilibriumProblem& problem, const EquilibriumOptions& options = {});

// The spectrum and motion at a known fixed point (used by SolveEquilibrium and continuation).
void Characterize(const models::Model& model, const EquilibriumProblem& problem,
                  const EquilibriumOptions& options, Equilibrium* eq);

}  // namespace sleigh::analysis
