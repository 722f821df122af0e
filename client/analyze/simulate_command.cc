// sleigh-analyze simulate MODEL [...]: integrates one model with CVODE and prints the trajectory
// t, x, y, theta, the model's named state, tau, lambda, energy; with --efficiency also the
// per-period v_net, E_in and mu of the last completed forcing period
// (models/include/sleigh/analysis/forced_response.h).
#include <cmath>
#include <memory>
#include <stdexcept>

#include "commands.h"
#include "sleigh/analysis/forced_response.h"
#include "sleigh/control/goal_grammar.h"
#include "sleigh/models/model.h"
#include "sleigh/sim/integrator.h"
#include "trajectory.h"

namespace sleigh::analyze {

std::string SimulateCommand(cli::ArgScanner& args) {
  if (args.done()) throw cli::UsageError("simulate needs a MODEL (see 'sleigh-analyze models')");
  const std::string id = args.Next();
  models::ParamMap params, init;
  control::PeriodicTorque torque;
  bool torque_given = false, efficiency = false;
  double t_end = 100.0, dt = 0.1;
  sim::IntegratorOptions options;
  cli::Format format = cli::Format::kCsv;
  models::EvalPath path = models::EvalPath::kClosedForm;
  while (!args.done()) {
    const std::string arg = args.Next();
    if (arg == "--param")
      cli::ParseAssignments("--param", args.Value(arg), &params);
    else if (arg == "--init")
      cli::ParseAssignments("--init", args.Value(arg), &init);
    else if (arg == "--torque") {
      torque = control::ParseTorque(args.Value(arg));
      torque_given = true;
    } else if (arg == "--t-end")
      t_end = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--dt")
      dt = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--rtol")
      options.rtol = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--atol")
      options.atol = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--max-steps")
      options.max_steps_per_call = cli::ParseCount(arg, args.Value(arg));
    else if (arg == "--format")
      format = cli::ParseFormat(args.Value(arg));
    else if (arg == "--engine")
      path = models::EvalPath::kEngine;
    else if (arg == "--bdf")
      options.method = sim::Method::kBdf;
    else if (arg == "--efficiency")
      efficiency = true;
    else
      throw cli::UsageError("simulate: unknown option '" + arg + "'");
  }
  if (!(t_end > 0.0)) throw cli::UsageError("--t-end must be > 0");
  if (!(dt > 0.0)) throw cli::UsageError("--dt must be > 0");
  if (t_end / dt > 5e6) throw cli::UsageError("--t-end / --dt gives more than 5e6 rows");
  sim::Validate(options);

  const auto model = models::MakeModel(id, params, path);
  const bool has_torque = torque.A != 0.0 || torque.tau0 != 0.0;
  if (torque_given && has_torque && !model->actuated())
    throw cli::UsageError("--torque: model '" + id + "' has no actuator");
  if (efficiency && (!torque_given || !model->actuated()))
    throw cli::UsageError("--efficiency needs a forced model and --torque periodic:...");
  const std::vector<double> x0 = models::InitialState(*model, init);

  // With --efficiency the integrated model carries the work and position quadratures, and the
  // integrator also stops on every period boundary so the per-period values are exact.
  std::unique_ptr<analysis::QuadratureModel> quadrature;
  if (efficiency) quadrature = std::make_unique<analysis::QuadratureModel>(*model);
  const models::Model& integrated = efficiency ? *quadrature : *model;
  const double period = 2.0 * M_PI / torque.Omega;
  std::unique_ptr<analysis::EfficiencyMeter> meter;
  if (efficiency) meter = std::make_unique<analysis::EfficiencyMeter>(*quadrature, 0.0, period);
  TrajectoryRecorder recorder(
      *model, format,
      efficiency ? std::vector<std::string>{"v_net", "E_in", "mu", "E_pos", "mu_pos"}
                 : std::vector<std::string>{});
  auto record = [&](double t, const double* x) {
    if (efficiency)
      recorder.Record(t, x, torque(t),
                      {meter->Speed(), meter->InputEnergy(), meter->Efficiency(),
                       meter->PositiveInputEnergy(), meter->PositiveEfficiency()});
    else
      recorder.Record(t, x, torque(t));
  };

  sim::Integrator integrator(integrated, options);
  integrator.Reset(0.0, efficiency ? quadrature->Augment(x0) : x0);
  auto tau_of_t = [&torque](double t, const double*) { return torque(t); };
  auto advance = [&](double t) {
    const sim::AdvanceResult r = integrator.AdvanceTo(t, tau_of_t);
    if (!r.ok())
      throw std::runtime_error("integration failed at t = " + std::to_string(integrator.time()) +
                               ": " + r.reason);
    if (meter) meter->Add(t, integrator.state());
  };
  if (meter) meter->Add(0.0, integrator.state());
  record(0.0, integrator.state());
  const long steps = static_cast<long>(std::ceil(t_end / dt - 1e-9));
  long boundary = 1;
  for (long k = 1; k <= steps; ++k) {
    const double t = std::min(t_end, k * dt);
    for (; efficiency && boundary * period < t - 1e-9 * period; ++boundary)
      advance(boundary * period);
    advance(t);
    record(t, integrator.state());
  }
  return recorder.text();
}

}  // namespace sleigh::analyze
