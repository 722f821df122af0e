// Test helper: integrate a catalogue model and sample it on a uniform grid.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <vector>

#include "sleigh/models/model.h"
#include "sleigh/sim/integrator.h"

namespace sleigh::testing {

struct Sample {
  double t;
  std::vector<double> x;
};

// Samples x(t) at t = 0, dt, 2 dt, ... t_end (inclusive) with tau(t, x).
inline std::vector<Sample> Simulate(const models::Model& model, std::vector<double> x0,
                                    double t_end, double dt,
                                    std::function<double(double, const double*)> tau,
                                    sim::IntegratorOptions options = {}) {
  sim::Integrator integrator(model, options);
  integrator.Reset(0.0, x0);
  std::vector<Sample> out{{0.0, x0}};
  const int steps = static_cast<int>(t_end / dt + 0.5);
  for (int k = 1; k <= steps; ++k) {
    const auto r = integrator.AdvanceTo(k * dt, tau);
    EXPECT_TRUE(r.ok()) << r.reason;
    if (!r.ok()) break;
    out.push_back({integrator.time(),
                   std::vector<double>(integrator.state(), integrator.state() + model.nx())});
  }
  return out;
}

inline double NoTorque(double, const double*) { return 0.0; }

// Tight tolerances for conservation checks.
inline sim::IntegratorOptions Tight() {
  sim::IntegratorOptions o;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.max_steps_per_call = 1000000;
  return o;
}

}  // namespace sleigh::testing
