#include "model_setup.h"

#include "sleigh/analysis/energy_scaling.h"

namespace sleigh::analyze {

bool ParseModelOption(const std::string& arg, cli::ArgScanner& args, ModelSetup* setup) {
  if (arg == "--param")
    cli::ParseAssignments(arg, args.Value(arg), &setup->params);
  else if (arg == "--init")
    cli::ParseAssignments(arg, args.Value(arg), &setup->init);
  else if (arg == "--energy") {
    setup->energy = cli::ParseNumber(arg, args.Value(arg));
    setup->energy_given = true;
  } else if (arg == "--engine")
    setup->path = models::EvalPath::kEngine;
  else
    return false;
  return true;
}

std::unique_ptr<models::Model> MakeSetupModel(const ModelSetup& setup) {
  return models::MakeModel(setup.id, setup.params, setup.path);
}

std::vector<double> SetupState(const models::Model& model, const ModelSetup& setup) {
  std::vector<double> x0 = models::InitialState(model, setup.init);
  if (setup.energy_given) x0 = analysis::ScaleToEnergy(model, x0, setup.energy);
  return x0;
}

}  // namespace sleigh::analyze
