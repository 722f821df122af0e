// Continuation of an equilibrium (equilibrium.h) in one parameter p, with its bifurcations.
//
// The family: G(y; p) = 0 with y = z (isolated fixed points) or y = (z, s) on an energy level
// (the unfolded system of equilibrium.h). p is
//   "E"    the energy level E0 (dG/dp = (0, .., 0, -1/scale), exact),
//   "tau"  the constant torque (dG/dp = d f_z / d tau from the AutoDiff Jacobian), or
//   any model parameter by name (scaled sets too, e.g. "eps"): the model is rebuilt at each p
//          and dG/dp is a central difference with step 1e-6 max(1, |p|) (the catalogue's
//          parameters are doubles, not AutoDiff scalars; dG/dy is AutoDiff all the same).
// Methods:
//   natural:           p_{k+1} = p_k + dp, secant predictor for y, Newton on G(y; p_{k+1}) = 0;
//                      stops at a fold (no solution beyond it) and says so;
//   pseudo-arclength:  Y = (y, p), tangent t_k (the kernel of [G_y G_p], oriented along the
//                      branch), predictor Y_k + ds t_k, corrector G = 0 and t_k . (Y - Y_pred) = 0;
//                      passes folds. Steps grow by 1.5 after an easy Newton and halve after a
//                      failure, within [min_step, max_step].
// The branch ends when p leaves [min(start, end), max(start, end)] (the last point is solved on
// the boundary), after max_points, or when the step falls below min_step.
//
// Events between consecutive points, each located by bisection until the bracket is below
// locate_tolerance (1e-6 by default) in p:
//   hopf          the real part of a complex pair changes sign (both points have complex
//                 eigenvalues); frequency = |Im lambda| there;
//   fold          a real eigenvalue crosses zero and the branch turns back in p (the tangent's
//                 p-component changes sign; bisection along the arclength, which pins p
//                 quadratically better);
//   branch_point  a real eigenvalue crosses zero and p keeps its direction (transcritical or
//                 pitchfork: another branch meets this one);
//   node_focus    the number of complex pairs changes (two real eigenvalues merge into a pair):
//                 not a bifurcation, a change of the linearization's type (the text counts its
//                 case-7 node -> focus at eps = 0.351 as one).
// The spectrum is that of D f_z, or of its restriction to the energy level (equilibrium.h).
#pragma once

#include <string>
#include <vector>

#include "sleigh/analysis/equilibrium.h"
#include "sleigh/models/model.h"

namespace sleigh::analysis {

struct ContinuationSetup {
  std::string model_id;
  models::ParamMap params;  // fixed parameters (p overrides its own)
  models::EvalPath path = models::EvalPath::kClosedForm;
  EquilibriumProblem problem;  // tau, energy level (p overrides its own)
  std::string parameter;       // "E", "tau" or a model parameter
};

struct ContinuationOptions {
  double start = 0.0, end = 1.0;  // range of p; the seed is solved at start
  double step = 1e-2;             // first step (in p for natural, arclength for pseudo-arclength)
  double max_step = 5e-2;         // largest step
  double min_step = 1e-9;         // smallest step before the branch is abandoned
  int max_points = 5000;
  bool arclength = true;           // pseudo-arclength (false: natural parameter)
  double locate_tolerance = 1e-6;  // events are located to this in p
  EquilibriumOptions equilibrium;
};

struct BranchPoint {
  double p = 0.0;
  Equilibrium eq;
};

struct BranchEvent {
  std::string kind;        // "hopf" | "fold" | "branch_point" | "node_focus"
  double p = 0.0;          // located value
  double bracket = 0.0;    // width of the final bracket in p
  double frequency = 0.0;  // [rad/s] |Im lambda| of the crossing pair (hopf)
  Equilibrium eq;          // at p
};

struct Branch {
  std::vector<BranchPoint> points;
  std::vector<BranchEvent> events;
  bool completed = false;  // reached the end of the range
  std::string message;     // why the branch stopped early
};

// Throws models::ParameterError for an unknown parameter, an empty range, bad steps, "E"
// without an energy level problem or "tau" on an unactuated model.
Branch Continue(const ContinuationSetup& setup, const std::vector<double>& seed,
                const ContinuationOptions& options);

}  // namespace sleigh::analysis
