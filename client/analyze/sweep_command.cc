// sleigh-analyze sweep MODEL --axis NAME=a:b:n ...: a grid of independent forced simulations
// (models/include/sleigh/analysis/sweep.h) on every core, resumable from its --out file
// (sweep_runner.h). Per point: v_net, the input energy per period E_in, the efficiency mu of
// Ch. 7, the mean turn rate and any requested window means and final values.
#include <thread>

#include "analysis_json.h"
#include "commands.h"
#include "sleigh/control/goal_grammar.h"
#include "sweep_runner.h"

namespace sleigh::analyze {
namespace {

struct SweepArgs {
  analysis::SweepSpec spec;
  SweepRunOptions run;
};

std::vector<std::string> Names(const std::string& option, const std::string& text) {
  std::vector<std::string> names = cli::Split(text, ',');
  for (const auto& n : names)
    if (n.empty()) throw cli::UsageError(option + ": empty name in '" + text + "'");
  return names;
}

SweepArgs ParseSweepArgs(cli::ArgScanner& args) {
  SweepArgs a;
  analysis::SweepSpec& s = a.spec;
  if (args.done()) throw cli::UsageError("sweep needs a MODEL (see 'sleigh-analyze models')");
  s.model_id = args.Next();
  a.run.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // The signature: every option that changes a row, in the order given.
  std::string signature = s.model_id;
  while (!args.done()) {
    const std::string arg = args.Next();
    auto value = [&]() -> const std::string& {
      const std::string& v = args.Value(arg);
      signature += " " + arg + " " + v;
      return v;
    };
    if (arg == "--param")
      cli::ParseAssignments(arg, value(), &s.params);
    else if (arg == "--init")
      cli::ParseAssignments(arg, value(), &s.init);
    else if (arg == "--torque")
      s.torque = control::ParseTorque(value(), "--torque");
    else if (arg == "--axis") {
      const std::string spec = value();
      const size_t eq = spec.find('=');
      if (eq == std::string::npos || eq == 0)
        throw cli::UsageError("--axis: '" + spec +
                              "' is not NAME=START:END:COUNT or NAME=V1,V2,..");
      s.axes.push_back(
          {spec.substr(0, eq), ParseValues("--axis " + spec.substr(0, eq), spec.substr(eq + 1))});
    } else if (arg == "--settle")
      s.response.settle_time = cli::ParseNumber(arg, value());
    else if (arg == "--settle-periods")
      s.response.settle_periods = static_cast<int>(cli::ParseCount(arg, value()));
    else if (arg == "--measure-periods")
      s.response.measure_periods = static_cast<int>(cli::ParseCount(arg, value()));
    else if (arg == "--mean") {
      const auto n = Names(arg, value());
      s.means.insert(s.means.end(), n.begin(), n.end());
    } else if (arg == "--final") {
      const auto n = Names(arg, value());
      s.finals.insert(s.finals.end(), n.begin(), n.end());
    } else if (arg == "--rtol")
      s.response.integrator.rtol = cli::ParseNumber(arg, value());
    else if (arg == "--atol")
      s.response.integrator.atol = cli::ParseNumber(arg, value());
    else if (arg == "--max-steps")
      s.response.integrator.max_steps_per_call = cli::ParseCount(arg, value());
    else if (arg == "--engine")
      s.path = models::EvalPath::kEngine, signature += " --engine";
    else if (arg == "--bdf")
      s.response.integrator.method = sim::Method::kBdf, signature += " --bdf";
    // run options: they do not change a row, so they are not part of the signature
    else if (arg == "--threads")
      a.run.threads = static_cast<int>(cli::ParseCount(arg, args.Value(arg)));
    else if (arg == "--out")
      a.run.out = args.Value(arg);
    else if (arg == "--progress")
      a.run.progress_interval = cli::ParseNumber(arg, args.Value(arg));
    else
      throw cli::UsageError("sweep: unknown option '" + arg + "'");
  }
  if (s.axes.empty()) throw cli::UsageError("sweep needs at least one --axis NAME=START:END:COUNT");
  if (s.response.measure_periods < 1) throw cli::UsageError("--measure-periods must be >= 1");
  if (a.run.threads < 1 || a.run.threads > 1024)
    throw cli::UsageError("--threads must be 1 .. 1024");
  if (a.run.progress_interval < 0.0) throw cli::UsageError("--progress must be >= 0");
  if (!(s.response.settle_time >= 0.0)) throw cli::UsageError("--settle must be >= 0");
  double count = 1.0;
  for (const auto& axis : s.axes) count *= static_cast<double>(axis.values.size());
  if (count > 1e7) throw cli::UsageError("the axes give more than 1e7 points");
  sim::Validate(s.response.integrator);
  a.run.signature = signature;
  return a;
}

}  // namespace

std::string SweepCommand(cli::ArgScanner& args) {
  const SweepArgs a = ParseSweepArgs(args);
  analysis::Validate(a.spec);
  return RunSweep(a.spec, a.run);
}

}  // namespace sleigh::analyze
