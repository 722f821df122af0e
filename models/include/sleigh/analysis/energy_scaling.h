// Puts a state on an energy level by scaling its velocities: x = [q; c v] with
//   c = sqrt((E - V(q)) / T(q, v)),
// since the kinetic energy T is quadratic in v. For a model without potential, dissipation or
// input (chaplygin, passive_rotor) this is an exact time rescaling: x(t) from [q; c v] is
// x(c t) from [q; v] with velocities times c, so Lyapunov exponents and frequencies scale by c
// = sqrt(E / E0), return times by 1/c, and Poincare points' velocities by c. That is how the
// text's energy levels (Ch. 5: E = 0.1127 from Fig. 5.2's state) are reached without changing
// the model's parameters.
#pragma once

#include <vector>

#include "sleigh/models/model.h"

namespace sleigh::analysis {

// Throws models::ParameterError("energy") unless E is finite, E > V(q) and T(q, v) > 0.
std::vector<double> ScaleToEnergy(const models::Model& model, std::vector<double> x, double E);

}  // namespace sleigh::analysis
