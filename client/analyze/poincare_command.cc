// sleigh-analyze poincare MODEL --section NAME=VALUE [...]: the points where a state coordinate
// crosses a value (modulo --period for an angle) and the return times, (5.27), Fig. 5.8, 5.11.
// One row per crossing: n, t, return_time, direction, the state (angles wrapped), energy.
#include <cmath>
#include <stdexcept>

#include "commands.h"
#include "model_setup.h"
#include "sleigh/analysis/poincare.h"
#include "sleigh/cli/table_writer.h"

namespace sleigh::analyze {
namespace {

struct PoincareArgs {
  ModelSetup setup;
  std::string section_name;
  double section_value = 0.0;
  double period = 0.0;
  analysis::Crossing crossing = analysis::Crossing::kIncreasing;
  analysis::PoincareOptions options;
  cli::Format format = cli::Format::kCsv;
};

// A number, or a multiple of pi: "2pi", "pi/2", "3pi/4", "-pi".
double ParseAngle(const std::string& what, const std::string& text) {
  const auto pi = text.find("pi");
  if (pi == std::string::npos) return cli::ParseNumber(what, text);
  const std::string head = text.substr(0, pi), tail = text.substr(pi + 2);
  double factor = 1.0;
  if (head == "-")
    factor = -1.0;
  else if (!head.empty())
    factor = cli::ParseNumber(what, head);
  double divisor = 1.0;
  if (!tail.empty()) {
    if (tail[0] != '/') throw cli::UsageError(what + ": '" + text + "', expected e.g. 2pi or pi/2");
    divisor = cli::ParseNumber(what, tail.substr(1));
    if (divisor == 0.0) throw cli::UsageError(what + ": division by zero in '" + text + "'");
  }
  return factor * M_PI / divisor;
}

PoincareArgs ParsePoincare(cli::ArgScanner& args) {
  if (args.done()) throw cli::UsageError("poincare needs a MODEL (see 'sleigh-analyze models')");
  PoincareArgs a;
  a.setup.id = args.Next();
  bool section_given = false, t_end_given = false;
  while (!args.done()) {
    const std::string arg = args.Next();
    if (ParseModelOption(arg, args, &a.setup)) continue;
    if (arg == "--section") {
      const std::string v = args.Value(arg);
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0)
        throw cli::UsageError("--section: '" + v + "', expected NAME=VALUE (e.g. delta=0)");
      a.section_name = v.substr(0, eq);
      a.section_value = ParseAngle(arg, v.substr(eq + 1));
      section_given = true;
    } else if (arg == "--period")
      a.period = ParseAngle(arg, args.Value(arg));
    else if (arg == "--direction") {
      const std::string d = args.Value(arg);
      if (d == "up")
        a.crossing = analysis::Crossing::kIncreasing;
      else if (d == "down")
        a.crossing = analysis::Crossing::kDecreasing;
      else if (d == "both")
        a.crossing = analysis::Crossing::kBoth;
      else
        throw cli::UsageError("--direction: '" + d + "', expected up, down or both");
    } else if (arg == "--transient")
      a.options.transient = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--t-end") {
      a.options.t_end = cli::ParseNumber(arg, args.Value(arg));
      t_end_given = true;
    } else if (arg == "--max-points")
      a.options.max_points = cli::ParseCount(arg, args.Value(arg));
    else if (arg == "--rtol")
      a.options.integrator.rtol = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--atol")
      a.options.integrator.atol = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--format")
      a.format = cli::ParseFormat(args.Value(arg));
    else
      throw cli::UsageError("poincare: unknown option '" + arg + "'");
  }
  if (!section_given) throw cli::UsageError("poincare needs --section NAME=VALUE");
  if (!(a.period >= 0.0)) throw cli::UsageError("--period must be >= 0 (0 = a single value)");
  if (!(a.options.transient >= 0.0)) throw cli::UsageError("--transient must be >= 0");
  if (!t_end_given) a.options.t_end = a.options.transient + 1000.0;
  if (!(a.options.t_end > a.options.transient))
    throw cli::UsageError("--t-end must be after --transient");
  if (a.options.max_points > 1000000) throw cli::UsageError("--max-points above 1e6");
  sim::Validate(a.options.integrator);
  return a;
}

}  // namespace

std::string PoincareCommand(cli::ArgScanner& args) {
  const PoincareArgs a = ParsePoincare(args);
  const auto model = MakeSetupModel(a.setup);
  const std::vector<double> x0 = SetupState(*model, a.setup);
  analysis::Section section;
  section.coordinate = model->IndexOf(a.section_name);
  if (section.coordinate < 0)
    throw cli::UsageError("--section: '" + a.section_name + "' is not a state of model '" +
                          a.setup.id + "'");
  section.value = a.section_value;
  section.period = a.period;
  section.crossing = a.crossing;
  const analysis::PoincareResult r = analysis::PoincareMap(*model, x0, section, a.options);

  std::vector<std::string> columns{"n", "t", "return_time", "direction"};
  for (const auto& name : model->StateNames()) columns.push_back(name);
  columns.push_back("energy");
  std::vector<bool> periodic;
  for (const auto& c : model->info().q) periodic.push_back(c.periodic);
  for (const auto& c : model->info().v) periodic.push_back(c.periodic);
  cli::TableWriter writer(a.format, columns);
  std::vector<double> row(columns.size());
  for (size_t n = 0; n < r.points.size(); ++n) {
    const auto& p = r.points[n];
    row[0] = static_cast<double>(n);
    row[1] = p.t;
    row[2] = p.return_time;
    row[3] = p.direction;
    for (int i = 0; i < model->nx(); ++i)
      row[4 + i] = periodic[i] ? models::WrapAngle(p.x[i]) : p.x[i];
    row[4 + model->nx()] = model->Energy(p.x.data());
    writer.Row(row);
  }
  return writer.text();
}

}  // namespace sleigh::analyze
