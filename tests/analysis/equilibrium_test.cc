// Equilibria with known answers (analysis/equilibrium.h): the Chaplygin sleigh's line family on
// an energy level, the viscous sleigh's circle under a constant torque, its rest point, the
// elastic rotor sleigh's circles of Sec. 6.3.
#include <gtest/gtest.h>

#include <cmath>

#include "sleigh/analysis/equilibrium.h"

namespace sleigh {
namespace {

using analysis::EquilibriumProblem;
using analysis::SolveEquilibrium;

// Newton stops at a residual of 1e-11 with an exact (AutoDiff) Jacobian, so the state is right
// to ~1e-11 times the inverse Jacobian's norm (O(1) here); eigenvalues of a well-conditioned
// small matrix follow to the same order. 1e-9 leaves two digits of room.
constexpr double kTol = 1e-9;

std::vector<double> State(const models::Model& model, const models::ParamMap& entries) {
  std::vector<double> x(model.nx(), 0.0);
  for (const auto& [name, value] : entries) x[model.IndexOf(name)] = value;
  return x;
}

// Chaplygin sleigh (2.15), m = J = b = 1: u_dot = b omega^2, omega_dot = -m b u omega / J',
// J' = J + m b^2 = 2, E = 1/2 m u^2 + 1/2 J' omega^2. Fixed points: omega = 0, any u (a family in
// E); on the level E: u = +-sqrt(2 E / m). D f_z = [[0, 2 b omega], [-m b omega / J', -m b u / J']]
// = [[0, 0], [0, -u/2]]: eigenvalue 0 along the family (left eigenvector grad E = (m u, 0)) and,
// restricted to the level (the omega direction), -m b u / J'. For E = 2: u = 2, lambda = -1
// (stable, the sleigh's forward motion), and u = -2, lambda = +1 (backward: unstable).
TEST(Equilibria, ChaplyginLineFamilyOnAnEnergyLevel) {
  const auto model = models::MakeModel("chaplygin");
  EquilibriumProblem level;
  level.energy = 2.0;
  const auto forward = SolveEquilibrium(*model, State(*model, {{"u", 1.0}, {"omega", 0.3}}), level);
  ASSERT_TRUE(forward.converged) << forward.message;
  EXPECT_NEAR(forward.x[model->IndexOf("u")], 2.0, kTol);
  EXPECT_NEAR(forward.x[model->IndexOf("omega")], 0.0, kTol);
  EXPECT_NEAR(forward.energy, 2.0, kTol);
  EXPECT_NEAR(forward.unfolding, 0.0, kTol);
  ASSERT_TRUE(forward.restricted);
  ASSERT_EQ(forward.spectrum.eigenvalues.size(), 1u);
  EXPECT_NEAR(forward.spectrum.eigenvalues[0].real(), -1.0, kTol);
  EXPECT_NEAR(forward.spectrum.eigenvalues[0].imag(), 0.0, kTol);
  EXPECT_EQ(forward.spectrum.stability, "stable");
  EXPECT_EQ(forward.motion.kind, "line");
  EXPECT_NEAR(forward.motion.speed, 2.0, kTol);

  const auto backward =
      SolveEquilibrium(*model, State(*model, {{"u", -1.5}, {"omega", 0.2}}), level);
  ASSERT_TRUE(backward.converged) << backward.message;
  EXPECT_NEAR(backward.x[model->IndexOf("u")], -2.0, kTol);
  EXPECT_NEAR(backward.spectrum.eigenvalues[0].real(), 1.0, kTol);
  EXPECT_EQ(backward.spectrum.stability, "unstable");

  // Without the energy level the full D f_z has the zero eigenvalue too: non-hyperbolic.
  const auto free = SolveEquilibrium(*model, State(*model, {{"u", 2.0}, {"omega", 0.0}}), {});
  ASSERT_TRUE(free.converged);
  EXPECT_EQ(free.spectrum.eigenvalues.size(), 2u);
  EXPECT_EQ(free.spectrum.stability, "non-hyperbolic");
}

// Viscous sleigh (3.1)-(3.2) under a constant torque tau: u_dot = b w^2 - (c/m) u,
// w_dot = (-m b u w + tau) / J', J' = I + m b^2. A fixed point needs u = m b w^2 / c and
// m b u w = tau, i.e. w^3 = tau c / (m^2 b^2): a circle. With the defaults m = 1, I = 1.5, b = 1,
// c = 0.5 and tau = 1: w = 0.5^(1/3) = 0.7937005260, u = 2 w^2 = 1.2599210499, J' = 2.5.
// D f_z = [[-c/m, 2 b w], [-m b w / J', -m b u / J']]: trace = -(c/m + m b u / J') = -1.0039684,
// det = (c b u + 2 m b^2 w^2) / J' = 3 m b^2 w^2 / J' = 0.7559526 > trace^2 / 4: a stable focus
// lambda = trace/2 +- i sqrt(det - trace^2/4) = -0.5019842 +- 0.7099046 i.
// The centre of mass C moves at speed sqrt(u^2 + b^2 w^2) on a circle of radius speed / w.
TEST(Equilibria, ViscousCircleUnderConstantTorque) {
  const auto model = models::MakeModel("viscous");
  EquilibriumProblem torque;
  torque.tau = 1.0;
  const auto eq = SolveEquilibrium(*model, State(*model, {{"u", 1.0}, {"omega", 1.0}}), torque);
  ASSERT_TRUE(eq.converged) << eq.message;
  const double w = std::cbrt(0.5), u = 2.0 * w * w, Jp = 2.5;
  EXPECT_NEAR(eq.x[model->IndexOf("omega")], w, kTol);
  EXPECT_NEAR(eq.x[model->IndexOf("u")], u, kTol);
  const double trace = -(0.5 + u / Jp), det = 3.0 * w * w / Jp;
  const double re = 0.5 * trace, im = std::sqrt(det - 0.25 * trace * trace);
  EXPECT_NEAR(re, -0.5019842, 1e-7);  // the hand values above
  EXPECT_NEAR(im, 0.7099046, 1e-7);
  ASSERT_EQ(eq.spectrum.eigenvalues.size(), 2u);
  EXPECT_FALSE(eq.restricted);
  EXPECT_NEAR(eq.spectrum.eigenvalues[0].real(), re, kTol);
  EXPECT_NEAR(std::abs(eq.spectrum.eigenvalues[0].imag()), im, kTol);
  EXPECT_NEAR(eq.spectrum.eigenvalues[1].real(), re, kTol);
  EXPECT_EQ(eq.spectrum.type, "stable focus");
  EXPECT_EQ(eq.motion.kind, "circle");
  EXPECT_NEAR(eq.motion.turn_rate, w, kTol);
  EXPECT_NEAR(eq.motion.radius, std::hypot(u, w) / w, kTol);
}

// Unforced, the viscous sleigh has one fixed point, rest: D f_z = [[-c/m, 0], [0, 0]], eigenvalues
// -c/m and 0 (a non-hyperbolic point: omega decays only through the u coupling, algebraically).
// An energy level is refused: the model dissipates.
TEST(Equilibria, ViscousRestAndNoEnergyLevel) {
  const auto model = models::MakeModel("viscous");
  const auto rest = SolveEquilibrium(*model, State(*model, {{"u", 0.3}, {"omega", 0.0}}), {});
  ASSERT_TRUE(rest.converged);
  EXPECT_NEAR(rest.x[model->IndexOf("u")], 0.0, kTol);
  EXPECT_NEAR(rest.spectrum.eigenvalues[0].real(), 0.0, kTol);
  EXPECT_NEAR(rest.spectrum.eigenvalues[1].real(), -0.5, kTol);
  EXPECT_EQ(rest.spectrum.stability, "non-hyperbolic");
  EXPECT_EQ(rest.motion.kind, "rest");

  EquilibriumProblem level;
  level.energy = 1.0;
  const auto none = SolveEquilibrium(*model, State(*model, {{"u", 1.0}, {"omega", 0.1}}), level);
  EXPECT_FALSE(none.converged);
  EXPECT_NE(none.message.find("does not conserve energy"), std::string::npos) << none.message;
}

// Elastic rotor sleigh, case 9 (Sec. 6.3; k1 = -7, k2 = 1, eps = 0.35, K = l = m = 1): a circle
// has omega2 = 0 and cos(delta*) = -m b / (m_r a) = -eps / (1 - eps)^2, and (u*, omega1*) solve
// (6.8) on the energy level. Its radius is the text's sqrt((u/omega)^2 + b^2) (here b is the
// distance P -> C, the reference point of the model's (x, y)).
TEST(Equilibria, ElasticRotorCircleOfSection63) {
  const double eps = 0.35;
  const auto model = models::MakeModel("elastic_rotor", {{"eps", eps}, {"k1", -7.0}, {"k2", 1.0}});
  EquilibriumProblem level;
  level.energy = 100.0;
  const auto eq =
      SolveEquilibrium(*model, State(*model, {{"delta", 2.5}, {"u", 3.0}, {"omega1", 6.0}}), level);
  ASSERT_TRUE(eq.converged) << eq.message;
  const double d = eq.x[model->IndexOf("delta")];
  EXPECT_NEAR(std::cos(d), -eps / ((1.0 - eps) * (1.0 - eps)), kTol);
  EXPECT_NEAR(eq.x[model->IndexOf("omega2")], 0.0, kTol);
  const double u = eq.x[model->IndexOf("u")], w = eq.x[model->IndexOf("omega1")];
  const double ma = (1.0 - eps) * (1.0 - eps), b = eps;  // m_r a, b
  const double residual_68 =
      -ma * u * w * std::cos(d) - ma * b * w * w * std::sin(d) + 14.0 * d - 4.0 * d * d * d;
  EXPECT_NEAR(residual_68, 0.0, 1e-8);  // (6.8), its terms O(100)
  EXPECT_NEAR(eq.energy, 100.0, 1e-9 * 100.0);
  EXPECT_EQ(eq.motion.kind, "circle");
  EXPECT_NEAR(eq.motion.radius, std::sqrt(u * u / (w * w) + b * b), kTol);
  EXPECT_EQ(eq.spectrum.eigenvalues.size(), 3u);  // restricted to the level: 4 - 1
}

// At a fixed point the text's chart (u eliminated through the energy, (6.6)) and the orthonormal
// restriction to the level give the same eigenvalues (similar matrices); LinearizeAt also puts
// the state on the level by u alone. Case 1 line at eps = 0.5, E = 3: u = sqrt(6).
TEST(Equilibria, ChartEliminatingUAgreesWithTheRestrictionAtAFixedPoint) {
  const auto model = models::MakeModel("elastic_rotor", {{"eps", 0.5}, {"k1", 1.0}});
  EquilibriumProblem level;
  level.energy = 3.0;
  const auto solved = SolveEquilibrium(*model, State(*model, {{"u", 2.0}, {"delta", 0.1}}), level);
  ASSERT_TRUE(solved.converged) << solved.message;
  const auto chart = analysis::LinearizeAt(*model, State(*model, {{"u", 99.0}}), level);
  EXPECT_NEAR(chart.x[model->IndexOf("u")], std::sqrt(6.0), kTol);
  EXPECT_TRUE(chart.message.empty()) << chart.message;  // a fixed point
  ASSERT_EQ(chart.spectrum.eigenvalues.size(), solved.spectrum.eigenvalues.size());
  for (size_t i = 0; i < chart.spectrum.eigenvalues.size(); ++i)
    EXPECT_LT(std::abs(chart.spectrum.eigenvalues[i] - solved.spectrum.eigenvalues[i]), 1e-8) << i;
  // Off a fixed point it says so.
  const auto off = analysis::LinearizeAt(*model, State(*model, {{"delta", 0.4}}), level);
  EXPECT_NE(off.message.find("not a fixed point"), std::string::npos);
}

// Seeds that reach the same point are merged; the set counts them.
TEST(Equilibria, DistinctSolutionsFromManySeeds) {
  const auto model = models::MakeModel("chaplygin");
  EquilibriumProblem level;
  level.energy = 0.5;
  std::vector<std::vector<double>> seeds;
  for (double u : {-2.0, -1.0, -0.5, 0.5, 1.0, 2.0})
    seeds.push_back(State(*model, {{"u", u}, {"omega", 0.1}}));
  const auto set = analysis::FindEquilibria(*model, seeds, level);
  ASSERT_EQ(set.equilibria.size(), 2u);
  EXPECT_EQ(set.failed, 0);
  EXPECT_EQ(set.seeds_reached[0] + set.seeds_reached[1], 6);
  for (const auto& eq : set.equilibria) EXPECT_NEAR(std::abs(eq.x[model->IndexOf("u")]), 1.0, kTol);
}

TEST(Equilibria, RejectsBadProblems) {
  const auto chaplygin = models::MakeModel("chaplygin");
  EquilibriumProblem torque;
  torque.tau = 1.0;
  EXPECT_THROW(SolveEquilibrium(*chaplygin, State(*chaplygin, {}), torque), models::ParameterError);
  EXPECT_THROW(SolveEquilibrium(*chaplygin, {1.0, 2.0}, {}), models::ParameterError);
  const auto viscous = models::MakeModel("viscous");
  torque.energy = 1.0;
  EXPECT_THROW(SolveEquilibrium(*viscous, State(*viscous, {}), torque), models::ParameterError);
}

}  // namespace
}  // namespace sleigh
