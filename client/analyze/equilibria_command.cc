// sleigh-analyze equilibria MODEL ...: fixed points of the reduced dynamics (relative equilibria:
// rest, lines, circles) from seeds or a seed grid, with their eigenvalues and stability
// (models/include/sleigh/analysis/equilibrium.h).
#include <nlohmann/json.hpp>

#include "analysis_json.h"
#include "commands.h"
#include "sleigh/analysis/equilibrium.h"
#include "sleigh/cli/table_writer.h"

namespace sleigh::analyze {
namespace {

struct EquilibriaArgs {
  std::string model;
  models::ParamMap params;
  std::vector<models::ParamMap> seeds;                            // --seed, one each
  std::vector<std::pair<std::string, std::vector<double>>> grid;  // --grid NAME=a:b:n
  analysis::EquilibriumProblem problem;
  models::EvalPath path = models::EvalPath::kClosedForm;
  ResultFormat format = ResultFormat::kJson;
  bool linearize = false;  // --linearize: the spectrum at each seed as given, no Newton
};

EquilibriaArgs ParseEquilibriaArgs(cli::ArgScanner& args) {
  EquilibriaArgs a;
  if (args.done()) throw cli::UsageError("equilibria needs a MODEL (see 'sleigh-analyze models')");
  a.model = args.Next();
  while (!args.done()) {
    const std::string arg = args.Next();
    if (arg == "--param") {
      cli::ParseAssignments(arg, args.Value(arg), &a.params);
    } else if (arg == "--seed") {
      a.seeds.emplace_back();
      cli::ParseAssignments(arg, args.Value(arg), &a.seeds.back());
    } else if (arg == "--grid") {
      const std::string spec = args.Value(arg);
      const size_t eq = spec.find('=');
      if (eq == std::string::npos || eq == 0)
        throw cli::UsageError("--grid: '" + spec + "' is not NAME=START:END:COUNT");
      a.grid.emplace_back(spec.substr(0, eq),
                          ParseValues("--grid " + spec.substr(0, eq), spec.substr(eq + 1)));
    } else if (arg == "--energy") {
      a.problem.energy = cli::ParseNumber(arg, args.Value(arg));
    } else if (arg == "--tau") {
      a.problem.tau = cli::ParseNumber(arg, args.Value(arg));
    } else if (arg == "--engine") {
      a.path = models::EvalPath::kEngine;
    } else if (arg == "--format") {
      a.format = ParseResultFormat(args.Value(arg));
    } else if (arg == "--linearize") {
      a.linearize = true;
    } else {
      throw cli::UsageError("equilibria: unknown option '" + arg + "'");
    }
  }
  size_t count = a.seeds.empty() ? 1 : a.seeds.size();
  for (const auto& [name, values] : a.grid) count *= values.size();
  if (count > 100000) throw cli::UsageError("--seed x --grid gives more than 100000 seeds");
  return a;
}

// Every --seed (or one empty seed) combined with every grid point; entries not named are 0.
std::vector<std::vector<double>> Seeds(const models::Model& model, const EquilibriaArgs& a) {
  std::vector<models::ParamMap> seeds =
      a.seeds.empty() ? std::vector<models::ParamMap>{{}} : a.seeds;
  for (const auto& [name, values] : a.grid) {
    std::vector<models::ParamMap> next;
    for (const auto& seed : seeds)
      for (double v : values) {
        models::ParamMap s = seed;
        s[name] = v;
        next.push_back(s);
      }
    seeds = next;
  }
  std::vector<std::vector<double>> out;
  for (const auto& s : seeds) {
    std::vector<double> x(model.nx(), 0.0);
    for (const auto& [name, value] : s) {
      const int i = model.IndexOf(name);
      if (i < 0)
        throw models::ParameterError(name, "not a state of model '" + model.info().id + "'");
      x[i] = value;
    }
    out.push_back(x);
  }
  return out;
}

}  // namespace

std::string EquilibriaCommand(cli::ArgScanner& args) {
  const EquilibriaArgs a = ParseEquilibriaArgs(args);
  const auto model = models::MakeModel(a.model, a.params, a.path);
  const auto seeds = Seeds(*model, a);
  analysis::EquilibriumSet set;
  if (a.linearize) {
    for (const auto& seed : seeds) {
      set.equilibria.push_back(analysis::LinearizeAt(*model, seed, a.problem));
      set.seeds_reached.push_back(1);
    }
  } else {
    set = analysis::FindEquilibria(*model, seeds, a.problem);
  }
  if (a.format == ResultFormat::kCsv) {
    const int k = model->nx() - analysis::kPoseSize;
    std::vector<std::string> columns = EquilibriumColumns(*model, k);
    columns.push_back("seeds_reached");
    cli::TableWriter writer(cli::Format::kCsv, columns);
    for (size_t i = 0; i < set.equilibria.size(); ++i) {
      std::vector<double> row = EquilibriumRow(set.equilibria[i], k);
      row.push_back(set.seeds_reached[i]);
      writer.Row(row);
    }
    return writer.text();
  }
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < set.equilibria.size(); ++i) {
    nlohmann::json e = EquilibriumJson(*model, set.equilibria[i]);
    e["seeds_reached"] = set.seeds_reached[i];
    if (!set.equilibria[i].message.empty()) e["message"] = set.equilibria[i].message;
    list.push_back(e);
  }
  nlohmann::json problem{{"tau", a.problem.tau},
                         {"energy", a.problem.energy ? Number(*a.problem.energy) : nullptr}};
  const nlohmann::json out{{"model", a.model},     {"params", model->Params()},
                           {"problem", problem},   {"seeds", seeds.size()},
                           {"failed", set.failed}, {"equilibria", list}};
  return out.dump(2) + "\n";
}

}  // namespace sleigh::analyze
