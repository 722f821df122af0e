// sleigh-analyze lyapunov MODEL [...]: the Lyapunov spectrum of the reduced dynamics by Benettin's
// method (Ch. 5, Fig. 5.9), as JSON: exponents, their sum beside the mean divergence (the sum
// rule), the settings and the convergence of the running estimates.
#include <nlohmann/json.hpp>

#include <cmath>

#include "commands.h"
#include "model_setup.h"
#include "sleigh/analysis/lyapunov.h"

namespace sleigh::analyze {
namespace {

struct LyapunovArgs {
  ModelSetup setup;
  std::vector<std::string> coordinates;
  analysis::LyapunovOptions options;
};

LyapunovArgs ParseLyapunov(cli::ArgScanner& args) {
  if (args.done()) throw cli::UsageError("lyapunov needs a MODEL (see 'sleigh-analyze models')");
  LyapunovArgs a;
  a.setup.id = args.Next();
  auto& o = a.options;
  while (!args.done()) {
    const std::string arg = args.Next();
    if (ParseModelOption(arg, args, &a.setup)) continue;
    if (arg == "--transient")
      o.transient = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--duration")
      o.duration = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--qr-interval")
      o.qr_interval = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--record")
      o.record_interval = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--coords")
      a.coordinates = cli::Split(args.Value(arg), ',');
    else if (arg == "--count")
      o.count = static_cast<int>(cli::ParseCount(arg, args.Value(arg)));
    else if (arg == "--seed")
      o.seed = static_cast<std::uint32_t>(cli::ParseCount(arg, args.Value(arg)));
    else if (arg == "--rtol")
      o.integrator.rtol = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--atol")
      o.integrator.atol = cli::ParseNumber(arg, args.Value(arg));
    else
      throw cli::UsageError("lyapunov: unknown option '" + arg + "'");
  }
  if (!(o.transient >= 0.0)) throw cli::UsageError("--transient must be >= 0");
  if (!(o.duration > 0.0)) throw cli::UsageError("--duration must be > 0");
  if (!(o.qr_interval > 0.0 && o.qr_interval <= o.duration))
    throw cli::UsageError("--qr-interval must be in (0, duration]");
  if (o.duration / o.qr_interval > 1e8)
    throw cli::UsageError("--duration / --qr-interval above 1e8");
  if (!(o.record_interval >= 0.0)) throw cli::UsageError("--record must be >= 0");
  if (o.record_interval > 0.0 && o.duration / o.record_interval > 1e5)
    throw cli::UsageError("--duration / --record above 1e5 rows");
  sim::Validate(o.integrator);
  return a;
}

}  // namespace

std::string LyapunovCommand(cli::ArgScanner& args) {
  LyapunovArgs a = ParseLyapunov(args);
  const auto model = MakeSetupModel(a.setup);
  const std::vector<double> x0 = SetupState(*model, a.setup);
  for (const auto& name : a.coordinates) {
    const int i = model->IndexOf(name);
    if (i < 0)
      throw cli::UsageError("--coords: '" + name + "' is not a state of '" + a.setup.id + "'");
    a.options.coordinates.push_back(i);
  }
  const analysis::LyapunovResult r = analysis::LyapunovSpectrum(*model, x0, a.options);

  const auto names = model->StateNames();
  std::vector<std::string> coordinates;
  for (int i : r.coordinates) coordinates.push_back(names[i]);
  nlohmann::json x0_json, history = nlohmann::json::array();
  for (int i = 0; i < model->nx(); ++i) x0_json[names[i]] = x0[i];
  for (size_t s = 0; s < r.record_times.size(); ++s)
    history.push_back({{"t", r.record_times[s]}, {"exponents", r.record_exponents[s]}});
  const auto& o = a.options;
  nlohmann::json out{{"model", a.setup.id},
                     {"method", "benettin_qr"},
                     {"params", model->Params()},
                     {"x0", x0_json},
                     {"energy", model->Energy(x0.data())},
                     {"coordinates", coordinates},
                     {"exponents", r.exponents},
                     {"sum", std::isnan(r.sum) ? nlohmann::json(nullptr) : nlohmann::json(r.sum)},
                     {"mean_divergence", r.mean_divergence},
                     {"time", r.time},
                     {"steps", r.steps},
                     {"settings",
                      {{"transient", o.transient},
                       {"duration", o.duration},
                       {"qr_interval", o.qr_interval},
                       {"seed", o.seed},
                       {"rtol", o.integrator.rtol},
                       {"atol", o.integrator.atol},
                       {"jacobian", "autodiff"},  // of the flow below (closed form or engine)
                       {"flow", models::ToString(model->path())}}},
                     {"convergence", history}};
  return out.dump(2) + "\n";
}

}  // namespace sleigh::analyze
