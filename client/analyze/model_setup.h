// Options shared by the commands that start one model from one state (poincare, lyapunov):
// --param k=v, --init k=v, --energy E (scale the velocities onto the energy level E, see
// sleigh/analysis/energy_scaling.h), --engine (evaluate the flow with the generic engine).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sleigh/cli/args.h"
#include "sleigh/models/model.h"

namespace sleigh::analyze {

struct ModelSetup {
  std::string id;
  models::ParamMap params, init;
  bool energy_given = false;
  double energy = 0.0;  // [J]
  models::EvalPath path = models::EvalPath::kClosedForm;
};

// Consumes `arg` (and its value) when it is one of the options above; false otherwise.
bool ParseModelOption(const std::string& arg, cli::ArgScanner& args, ModelSetup* setup);

// The model and its initial state (default state, --init overrides, then --energy).
std::unique_ptr<models::Model> MakeSetupModel(const ModelSetup& setup);
std::vector<double> SetupState(const models::Model& model, const ModelSetup& setup);

}  // namespace sleigh::analyze
