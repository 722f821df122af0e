// sleigh-analyze psd --column NAME [--csv FILE|-] [...]: the Welch power spectral density of one
// column of a uniformly sampled CSV (the output of `simulate`, read from a file or stdin), Figs.
// 5.12-5.13. Rows f, psd; after CSV or a table a last '#' line holds the summary as JSON
// (segments, df, and Parseval's two sides: the integral of the density and the variance).
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "commands.h"
#include "sleigh/analysis/psd.h"
#include "sleigh/cli/table_writer.h"

namespace sleigh::analyze {
namespace {

struct PsdArgs {
  std::string csv = "-";
  std::string column, t_column = "t";
  double from = -INFINITY, to = INFINITY;
  analysis::WelchOptions options;
  cli::Format format = cli::Format::kCsv;
};

PsdArgs ParsePsd(cli::ArgScanner& args) {
  PsdArgs a;
  while (!args.done()) {
    const std::string arg = args.Next();
    if (arg == "--csv")
      a.csv = args.Value(arg);
    else if (arg == "--column")
      a.column = args.Value(arg);
    else if (arg == "--t-column")
      a.t_column = args.Value(arg);
    else if (arg == "--from")
      a.from = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--to")
      a.to = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--segment")
      a.options.segment = cli::ParseCount(arg, args.Value(arg));
    else if (arg == "--overlap")
      a.options.overlap = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--format")
      a.format = cli::ParseFormat(args.Value(arg));
    else
      throw cli::UsageError("psd: unknown option '" + arg + "'");
  }
  if (a.column.empty()) throw cli::UsageError("psd needs --column NAME");
  if (a.options.segment < 8) throw cli::UsageError("--segment must be >= 8 samples");
  if (!(a.options.overlap >= 0.0 && a.options.overlap < 1.0))
    throw cli::UsageError("--overlap must be in [0, 1)");
  if (!(a.to > a.from)) throw cli::UsageError("--to must be after --from");
  return a;
}

// The (t, column) pairs of a CSV with a header row; '#' lines are skipped.
void ReadColumns(std::istream& in, const PsdArgs& a, std::vector<double>* t,
                 std::vector<double>* x) {
  std::string line;
  int it = -1, ix = -1;
  size_t width = 0;
  long line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = cli::Split(line, ',');
    if (it < 0 && ix < 0 && width == 0) {
      width = fields.size();
      for (size_t i = 0; i < fields.size(); ++i) {
        if (fields[i] == a.t_column) it = static_cast<int>(i);
        if (fields[i] == a.column) ix = static_cast<int>(i);
      }
      if (it < 0) throw cli::UsageError("--t-column: no column '" + a.t_column + "' in the CSV");
      if (ix < 0) throw cli::UsageError("--column: no column '" + a.column + "' in the CSV");
      continue;
    }
    if (fields.size() != width)
      throw cli::UsageError("CSV line " + std::to_string(line_number) + " has " +
                            std::to_string(fields.size()) + " fields, the header " +
                            std::to_string(width));
    const std::string where = "CSV line " + std::to_string(line_number);
    const double tv = cli::ParseNumber(where, fields[it]);
    if (tv < a.from || tv > a.to) continue;
    t->push_back(tv);
    x->push_back(cli::ParseNumber(where, fields[ix]));
  }
  if (width == 0) throw cli::UsageError("the CSV is empty");
}

}  // namespace

std::string PsdCommand(cli::ArgScanner& args) {
  const PsdArgs a = ParsePsd(args);
  std::vector<double> t, x;
  if (a.csv == "-") {
    ReadColumns(std::cin, a, &t, &x);
  } else {
    std::ifstream file(a.csv);
    if (!file) throw cli::UsageError("--csv: cannot open '" + a.csv + "'");
    ReadColumns(file, a, &t, &x);
  }
  if (t.size() < 8) throw cli::UsageError("psd needs at least 8 samples in the chosen range");
  // Uniform sampling: every step within 1e-6 of the first (the CSV prints 10 digits).
  const double dt = t[1] - t[0];
  if (!(dt > 0.0)) throw cli::UsageError("the time column must increase");
  for (size_t i = 1; i < t.size(); ++i)
    if (std::abs(t[i] - t[i - 1] - dt) > 1e-6 * dt)
      throw cli::UsageError("the samples are not uniform: step " + std::to_string(t[i] - t[i - 1]) +
                            " at t = " + std::to_string(t[i]) + " after " + std::to_string(dt));
  const double mean_dt = (t.back() - t.front()) / (t.size() - 1);
  const analysis::Spectrum s = analysis::WelchPsd(x, mean_dt, a.options);

  cli::TableWriter writer(a.format, {"f", "psd"});
  for (size_t j = 0; j < s.frequency.size(); ++j) writer.Row({s.frequency[j], s.density[j]});
  const nlohmann::json summary{{"summary",
                                {{"column", a.column},
                                 {"dt", mean_dt},
                                 {"samples", x.size()},
                                 {"t_first", t.front()},
                                 {"t_last", t.back()},
                                 {"segment", s.segment},
                                 {"segments", s.segments},
                                 {"df", s.df},
                                 {"window", "hann"},
                                 {"overlap", a.options.overlap},
                                 {"integral", s.integral},
                                 {"variance", s.variance}}}};
  std::string out = writer.text();
  out += (a.format == cli::Format::kJsonl ? "" : "# ") + summary.dump() + "\n";
  return out;
}

}  // namespace sleigh::analyze
