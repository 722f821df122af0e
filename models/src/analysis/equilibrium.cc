#include "sleigh/analysis/equilibrium.h"

#include <algorithm>
#include <cmath>

#include "sleigh/sim/newton.h"

namespace sleigh::analysis {
namespace {

void CheckProblem(const models::Model& model, const std::vector<double>& seed,
                  const EquilibriumProblem& problem) {
  if (static_cast<int>(seed.size()) != model.nx())
    throw models::ParameterError("seed", "needs " + std::to_string(model.nx()) + " entries");
  models::RequireFinite("tau", problem.tau);
  if (problem.tau != 0.0 && !model.actuated())
    throw models::ParameterError("tau", "model '" + model.info().id + "' has no actuator");
  if (problem.energy) {
    models::RequireFinite("energy", *problem.energy);
    if (problem.tau != 0.0)
      throw models::ParameterError("energy", "an energy level needs tau = 0 (a torque does work)");
  }
}

// Periodic shape angles (free rotors) wrapped, the pose zeroed.
void Normalize(const models::Model& model, std::vector<double>* x) {
  const auto& q = model.info().q;
  for (int i = 0; i < kPoseSize; ++i) (*x)[i] = 0.0;
  for (size_t i = kPoseSize; i < q.size(); ++i)
    if (q[i].periodic) (*x)[i] = models::WrapAngle((*x)[i]);
}

}  // namespace

void Characterize(const models::Model& model, const EquilibriumProblem& problem,
                  const EquilibriumOptions& options, Equilibrium* eq) {
  Eigen::MatrixXd J;
  Eigen::VectorXd grad;
  eq->energy = ReducedEnergyGradient(model, eq->x, &grad);
  if (!ReducedJacobian(model, eq->x, problem.tau, &J)) {
    eq->converged = false;
    eq->message = "the Jacobian is not finite at the solution";
    return;
  }
  eq->restricted = problem.energy.has_value() && grad.norm() > 0.0;
  eq->spectrum = Classify(eq->restricted ? RestrictToLevel(J, grad) : J, options.eigen_tolerance);
  eq->motion = ClassifyMotion(model, eq->x, problem.tau, options.eigen_tolerance);
}

Equilibrium SolveEquilibrium(const models::Model& model, const std::vector<double>& seed,
                             const EquilibriumProblem& problem, const EquilibriumOptions& options) {
  CheckProblem(model, seed, problem);
  const int n = model.nx() - kPoseSize;
  const bool on_level = problem.energy.has_value();
  const int m = on_level ? n + 1 : n;
  Equilibrium eq;

  // Unfolding direction w = grad E at the seed, normalized (see the header).
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  if (on_level) {
    ReducedEnergyGradient(model, seed, &w);
    if (!(w.norm() > 0.0) || !w.allFinite()) {
      eq.message = "grad E vanishes at the seed; move the seed off the rest point";
      return eq;
    }
    w.normalize();
  }

  const double energy_scale = on_level ? std::max(1.0, std::abs(*problem.energy)) : 1.0;
  std::vector<double> x = seed;
  sim::ResidualFn residual = [&](const double* y, double* G, double* jacobian) {
    for (int i = 0; i < n; ++i) x[kPoseSize + i] = y[i];
    Eigen::VectorXd f;
    if (!ReducedRates(model, x, problem.tau, &f)) return false;
    const double s = on_level ? y[n] : 0.0;
    for (int i = 0; i < n; ++i) G[i] = f(i) + s * w(i);
    // The level equation relative to the energy's scale, so that the residual tolerance means
    // the same at E = 1e-3 and at E = 1e3.
    Eigen::VectorXd grad;
    if (on_level) G[n] = (ReducedEnergyGradient(model, x, &grad) - *problem.energy) / energy_scale;
    if (jacobian != nullptr) {
      Eigen::MatrixXd J;
      if (!ReducedJacobian(model, x, problem.tau, &J)) return false;
      Eigen::Map<Eigen::MatrixXd> out(jacobian, m, m);
      out.setZero();
      out.topLeftCorner(n, n) = J;
      if (on_level) {
        out.block(0, n, n, 1) = w;
        out.block(n, 0, 1, n) = grad.transpose() / energy_scale;
      }
    }
    return true;
  };
  std::vector<double> y(seed.begin() + kPoseSize, seed.end());
  if (on_level) y.push_back(0.0);
  // f_z is quadratic in the velocities: its round-off, and so the reachable residual, grows
  // like the square of the state's largest entry.
  double scale = 1.0;
  for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(seed[kPoseSize + i]));
  sim::NewtonOptions newton;
  newton.residual_tolerance = options.residual_tolerance * scale * scale;
  newton.max_iterations = options.max_iterations;
  const sim::NewtonResult r = sim::SolveNewton(residual, &y, true, newton);
  eq.iterations = r.iterations;
  eq.residual = r.residual_norm;
  eq.x = FullState(std::vector<double>(y.begin(), y.begin() + n));
  eq.unfolding = on_level ? y[n] : 0.0;
  eq.converged = r.converged;
  if (!r.converged) {
    eq.message = "Newton did not converge: " + r.reason;
    return eq;
  }
  if (on_level && std::abs(eq.unfolding) > 1e3 * newton.residual_tolerance) {
    eq.converged = false;
    eq.message =
        "not a fixed point: the model does not conserve energy with these parameters "
        "(unfolding s = " +
        models::FormatValue(eq.unfolding) + "); solve without an energy level";
    return eq;
  }
  Normalize(model, &eq.x);
  Characterize(model, problem, options, &eq);
  return eq;
}

Equilibrium LinearizeAt(const models::Model& model, const std::vector<double>& x,
                        const EquilibriumProblem& problem, const EquilibriumOptions& options) {
  CheckProblem(model, x, problem);
  Equilibrium eq;
  eq.x = x;
  const int u = model.nq();  // the first reduced velocity
  if (problem.energy) {
    // E(u) = a0 + a1 u + a2 u^2 at the other entries fixed: three evaluations, exact.
    std::vector<double> probe = x;
    probe[u] = 0.0;
    const double a0 = model.Energy(probe.data());
    probe[u] = 1.0;
    const double ep = model.Energy(probe.data());
    probe[u] = -1.0;
    const double em = model.Energy(probe.data());
    const double a1 = 0.5 * (ep - em), a2 = 0.5 * (ep + em) - a0;
    const double disc = a1 * a1 - 4.0 * a2 * (a0 - *problem.energy);
    if (!(a2 > 0.0) || disc < 0.0)
      throw models::ParameterError("energy", "no u puts this state on the level E = " +
                                                 models::FormatValue(*problem.energy));
    eq.x[u] = (-a1 + std::sqrt(disc)) / (2.0 * a2);
  }
  Normalize(model, &eq.x);
  Eigen::VectorXd f, grad;
  Eigen::MatrixXd J;
  if (!ReducedRates(model, eq.x, problem.tau, &f) ||
      !ReducedJacobian(model, eq.x, problem.tau, &J)) {
    eq.message = "the model is not defined at this state";
    return eq;
  }
  eq.energy = ReducedEnergyGradient(model, eq.x, &grad);
  eq.residual = f.lpNorm<Eigen::Infinity>();
  eq.converged = true;
  eq.restricted = problem.energy.has_value();
  eq.spectrum = Classify(eq.restricted ? EliminateAlongLevel(J, grad, u - kPoseSize) : J,
                         options.eigen_tolerance);
  eq.motion = ClassifyMotion(model, eq.x, problem.tau, options.eigen_tolerance);
  if (eq.residual > 1e3 * options.residual_tolerance)
    eq.message = "not a fixed point (|f| = " + models::FormatValue(eq.residual) +
                 "): the derivative of the vector field there";
  return eq;
}

EquilibriumSet FindEquilibria(const models::Model& model,
                              const std::vector<std::vector<double>>& seeds,
                              const EquilibriumProblem& problem,
                              const EquilibriumOptions& options) {
  EquilibriumSet set;
  const auto& q = model.info().q;
  auto same = [&](const std::vector<double>& a, const std::vector<double>& b) {
    double scale = 1.0, diff = 0.0;
    for (size_t i = kPoseSize; i < a.size(); ++i) {
      double d = a[i] - b[i];
      if (i < q.size() && q[i].periodic) d = models::WrapAngle(d);
      diff = std::max(diff, std::abs(d));
      scale = std::max(scale, std::abs(a[i]));
    }
    return diff <= options.distinct_tolerance * scale;
  };
  for (const auto& seed : seeds) {
    const Equilibrium eq = SolveEquilibrium(model, seed, problem, options);
    if (!eq.converged) {
      ++set.failed;
      continue;
    }
    size_t k = 0;
    while (k < set.equilibria.size() && !same(set.equilibria[k].x, eq.x)) ++k;
    if (k == set.equilibria.size()) {
      set.equilibria.push_back(eq);
      set.seeds_reached.push_back(0);
    }
    ++set.seeds_reached[k];
  }
  return set;
}

}  // namespace sleigh::analysis
