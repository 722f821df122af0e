// sleigh-analyze continue MODEL --vary P --from A --to B ...: an equilibrium followed in one
// parameter (natural or pseudo-arclength) with its folds, Hopf points, branch points and
// node-focus changes located by bisection (models/include/sleigh/analysis/continuation.h).
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "analysis_json.h"
#include "commands.h"
#include "sleigh/analysis/continuation.h"
#include "sleigh/cli/table_writer.h"

namespace sleigh::analyze {
namespace {

struct ContinueArgs {
  analysis::ContinuationSetup setup;
  analysis::ContinuationOptions options;
  models::ParamMap seed;
  bool from_given = false, to_given = false, max_step_given = false;
  ResultFormat format = ResultFormat::kJson;
};

ContinueArgs ParseContinueArgs(cli::ArgScanner& args) {
  ContinueArgs a;
  if (args.done()) throw cli::UsageError("continue needs a MODEL (see 'sleigh-analyze models')");
  a.setup.model_id = args.Next();
  while (!args.done()) {
    const std::string arg = args.Next();
    if (arg == "--param")
      cli::ParseAssignments(arg, args.Value(arg), &a.setup.params);
    else if (arg == "--seed")
      cli::ParseAssignments(arg, args.Value(arg), &a.seed);
    else if (arg == "--vary")
      a.setup.parameter = args.Value(arg);
    else if (arg == "--from")
      a.options.start = cli::ParseNumber(arg, args.Value(arg)), a.from_given = true;
    else if (arg == "--to")
      a.options.end = cli::ParseNumber(arg, args.Value(arg)), a.to_given = true;
    else if (arg == "--energy")
      a.setup.problem.energy = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--tau")
      a.setup.problem.tau = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--step")
      a.options.step = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--max-step")
      a.options.max_step = cli::ParseNumber(arg, args.Value(arg)), a.max_step_given = true;
    else if (arg == "--max-points")
      a.options.max_points = static_cast<int>(cli::ParseCount(arg, args.Value(arg)));
    else if (arg == "--locate-tol")
      a.options.locate_tolerance = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--natural")
      a.options.arclength = false;
    else if (arg == "--engine")
      a.setup.path = models::EvalPath::kEngine;
    else if (arg == "--format")
      a.format = ParseResultFormat(args.Value(arg));
    else
      throw cli::UsageError("continue: unknown option '" + arg + "'");
  }
  if (a.setup.parameter.empty())
    throw cli::UsageError("continue needs --vary PARAMETER (E, tau or a model parameter)");
  if (!a.from_given || !a.to_given) throw cli::UsageError("continue needs --from and --to");
  if (a.options.start == a.options.end) throw cli::UsageError("--from and --to must differ");
  if (!(a.options.step > 0.0)) throw cli::UsageError("--step must be > 0");
  if (!(a.options.locate_tolerance > 0.0)) throw cli::UsageError("--locate-tol must be > 0");
  if (a.options.max_points < 2) throw cli::UsageError("--max-points must be >= 2");
  if (a.setup.parameter == "E" && a.setup.problem.energy)
    throw cli::UsageError("--vary E sets the energy level; drop --energy");
  if (a.setup.parameter == "tau" && a.setup.problem.tau != 0.0)
    throw cli::UsageError("--vary tau sets the torque; drop --tau");
  if (!a.max_step_given)
    a.options.max_step = std::max(a.options.step, std::abs(a.options.end - a.options.start) / 50.0);
  if (!(a.options.max_step >= a.options.step))
    throw cli::UsageError("--max-step must be >= --step");
  return a;
}

nlohmann::json EventJson(const models::Model& model, const analysis::BranchEvent& e) {
  nlohmann::json j = EquilibriumJson(model, e.eq);
  j["kind"] = e.kind;
  j["p"] = e.p;
  j["bracket"] = e.bracket;
  if (e.kind == "hopf") j["frequency"] = e.frequency;
  return j;
}

}  // namespace

std::string ContinueCommand(cli::ArgScanner& args) {
  const ContinueArgs a = ParseContinueArgs(args);
  models::ParamMap params = a.setup.params;
  if (a.setup.parameter != "E" && a.setup.parameter != "tau")
    params[a.setup.parameter] = a.options.start;
  const auto model = models::MakeModel(a.setup.model_id, params, a.setup.path);
  std::vector<double> seed(model->nx(), 0.0);
  for (const auto& [name, value] : a.seed) {
    const int i = model->IndexOf(name);
    if (i < 0)
      throw models::ParameterError(name, "not a state of model '" + a.setup.model_id + "'");
    seed[i] = value;
  }
  const analysis::Branch branch = analysis::Continue(a.setup, seed, a.options);
  if (branch.points.empty()) throw std::runtime_error("continue: " + branch.message);

  if (a.format == ResultFormat::kCsv) {
    const int k = model->nx() - analysis::kPoseSize - (branch.points.front().eq.restricted ? 1 : 0);
    std::vector<std::string> columns{"p"};
    for (const auto& c : EquilibriumColumns(*model, k)) columns.push_back(c);
    cli::TableWriter writer(cli::Format::kCsv, columns);
    for (const auto& point : branch.points) {
      std::vector<double> row{point.p};
      for (double v : EquilibriumRow(point.eq, k)) row.push_back(v);
      writer.Row(row);
    }
    std::string text = writer.text();
    for (const auto& e : branch.events) text += "# event " + EventJson(*model, e).dump() + "\n";
    return text;
  }
  nlohmann::json points = nlohmann::json::array(), events = nlohmann::json::array();
  for (const auto& point : branch.points) {
    nlohmann::json j = EquilibriumJson(*model, point.eq);
    j["p"] = point.p;
    points.push_back(j);
  }
  for (const auto& e : branch.events) events.push_back(EventJson(*model, e));
  const nlohmann::json out{{"model", a.setup.model_id},
                           {"parameter", a.setup.parameter},
                           {"method", a.options.arclength ? "pseudo-arclength" : "natural"},
                           {"completed", branch.completed},
                           {"message", branch.message},
                           {"events", events},
                           {"points", points}};
  return out.dump(2) + "\n";
}

}  // namespace sleigh::analyze
