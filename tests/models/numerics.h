// Test helpers: numerical derivatives of a model's energy and the rejection of bad parameters.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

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

}  // namespace sleigh::testing
