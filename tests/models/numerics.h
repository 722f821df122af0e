// Test helpers: numerical derivatives of a model's energy and the rejection of bad parameters.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "sleigh/models/engine.h"
#include "sleigh/models/model.h"

namespace sleigh::testing {

// dE/dt = grad E(x) . x_dot(x, tau) with a central-difference gradient (step h: truncation
// O(h^2 E'''), round-off O(1e-16 E / h); about 1e-10 relative for h = 1e-5 and O(1) states).
inline double NumericalEnergyRate(const models::Model& model, const std::vector<double>& x,
                                  double tau, double h = 1e-5) {
  std::vector<double> xdot(x.size()), a = x, b = x;
  model.Derivatives(x.data(), tau, xdot.data(), nullptr);
  double rate = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    a[i] = x[i] + h;
    b[i] = x[i] - h;
    rate += (model.Energy(a.data()) - model.Energy(b.data())) / (2.0 * h) * xdot[i];
    a[i] = b[i] = x[i];
  }
  return rate;
}

// Expects `f` to throw ParameterError naming `name`.
template <class F>
void ExpectRejected(F f, const std::string& name) {
  try {
    f();
    ADD_FAILURE() << "expected ParameterError for '" << name << "'";
  } catch (const models::ParameterError& e) {
    EXPECT_EQ(e.name(), name) << e.what();
  }
}

// Without friction the only external force on a sleigh whose input is internal is the constraint
// force at P along Y_b, so lambda = m a_cm . Y_b. The centre-of-mass velocity is (1/m) of the
// first two rows of M(q) q_dot (M_00 = M_11 = m); its acceleration is a central difference along
// the forced vector field (h = 1e-6: error ~1e-9 relative, bound 1e-6). Shapes are drawn from
// [shape_lo, shape_hi], velocities from [-1, 1], torques from [-tau_scale, tau_scale].
template <class System>
void ExpectLambdaIsLateralForceOnCentreOfMass(const typename System::Params& p, double shape_lo,
                                              double shape_hi, double tau_scale, unsigned seed) {
  constexpr int nq = System::kNq, nx = System::kNq + System::kNv;
  const auto model = models::MakeModel(System::Info().id, System::Table().ToMap(p));
  auto cm_velocity = [&](const double* x, double* m) {
    double f[nx];
    model->Derivatives(x, 0.0, f, nullptr);  // q_dot = S v does not depend on tau
    const models::Vec<double, nq> q(x), q_dot(f);
    const auto M = System::template MassMatrix<double>(p, q);
    *m = M(0, 0);
    return models::Vec<double, 2>((M.row(0) * q_dot)(0) / *m, (M.row(1) * q_dot)(0) / *m);
  };
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pose(-2.0, 2.0), shape(shape_lo, shape_hi), vel(-1.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    double x[nx];
    for (int i = 0; i < nx; ++i) x[i] = i < 3 ? pose(rng) : (i < nq ? shape(rng) : vel(rng));
    const double tau = tau_scale * vel(rng);
    double f[nx], lambda = 0.0, m = 0.0;
    ASSERT_TRUE(model->Derivatives(x, tau, f, &lambda));
    const double h = 1e-6;
    double xp[nx], xm[nx];
    for (int i = 0; i < nx; ++i) xp[i] = x[i] + h * f[i], xm[i] = x[i] - h * f[i];
    const models::Vec<double, 2> a = (cm_velocity(xp, &m) - cm_velocity(xm, &m)) / (2 * h);
    const double lateral = -std::sin(x[2]) * a(0) + std::cos(x[2]) * a(1);
    EXPECT_NEAR(lambda, m * lateral, 1e-6 * (1.0 + std::abs(lambda))) << "trial " << trial;
  }
}

}  // namespace sleigh::testing
