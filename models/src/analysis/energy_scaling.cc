#include "sleigh/analysis/energy_scaling.h"

#include <cmath>

#include "sleigh/models/params.h"

namespace sleigh::analysis {

std::vector<double> ScaleToEnergy(const models::Model& model, std::vector<double> x, double E) {
  using models::ParameterError;
  if (static_cast<int>(x.size()) != model.nx())
    throw ParameterError("x", "needs " + std::to_string(model.nx()) + " entries");
  if (!std::isfinite(E)) throw ParameterError("energy", "must be finite");
  const double V = model.PotentialEnergy(x.data());
  const double T = model.KineticEnergy(x.data());
  if (!(T > 0.0)) throw ParameterError("energy", "the state has no kinetic energy to scale");
  if (!(E > V))
    throw ParameterError("energy",
                         "must exceed the potential energy V(q) = " + models::FormatValue(V));
  const double c = std::sqrt((E - V) / T);
  for (int i = model.nq(); i < model.nx(); ++i) x[i] *= c;
  return x;
}

}  // namespace sleigh::analysis
