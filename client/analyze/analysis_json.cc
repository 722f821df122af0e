#include "analysis_json.h"

#include <cmath>
#include <limits>

namespace sleigh::analyze {

nlohmann::json Number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json StateJson(const models::Model& model, const std::vector<double>& x) {
  nlohmann::json out = nlohmann::json::object();
  const std::vector<std::string> names = model.StateNames();
  for (size_t i = analysis::kPoseSize; i < names.size(); ++i) out[names[i]] = Number(x[i]);
  return out;
}

nlohmann::json EigenvaluesJson(const analysis::Spectrum& s) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& l : s.eigenvalues) out.push_back({Number(l.real()), Number(l.imag())});
  return out;
}

nlohmann::json EquilibriumJson(const models::Model& model, const analysis::Equilibrium& eq) {
  return {{"state", StateJson(model, eq.x)},
          {"energy", Number(eq.energy)},
          {"motion",
           {{"kind", eq.motion.kind},
            {"speed", Number(eq.motion.speed)},
            {"turn_rate", Number(eq.motion.turn_rate)},
            {"radius", Number(eq.motion.radius)}}},
          {"eigenvalues", EigenvaluesJson(eq.spectrum)},
          {"restricted_to_energy_level", eq.restricted},
          {"sigma", Number(eq.spectrum.sigma)},
          {"stability", eq.spectrum.stability},
          {"type", eq.spectrum.type},
          {"residual", Number(eq.residual)},
          {"iterations", eq.iterations}};
}

std::vector<std::string> EquilibriumColumns(const models::Model& model, int eigenvalues) {
  const std::vector<std::string> names = model.StateNames();
  std::vector<std::string> columns(names.begin() + analysis::kPoseSize, names.end());
  for (const char* c :
       {"energy", "speed", "turn_rate", "radius", "sigma", "unstable", "complex_pairs"})
    columns.push_back(c);
  for (int i = 1; i <= eigenvalues; ++i) {
    columns.push_back("re" + std::to_string(i));
    columns.push_back("im" + std::to_string(i));
  }
  return columns;
}

std::vector<double> EquilibriumRow(const analysis::Equilibrium& eq, int eigenvalues) {
  std::vector<double> row(eq.x.begin() + analysis::kPoseSize, eq.x.end());
  row.insert(row.end(), {eq.energy, eq.motion.speed, eq.motion.turn_rate, eq.motion.radius,
                         eq.spectrum.sigma, static_cast<double>(eq.spectrum.unstable),
                         static_cast<double>(eq.spectrum.complex_pairs)});
  for (int i = 0; i < eigenvalues; ++i) {
    const bool have = i < static_cast<int>(eq.spectrum.eigenvalues.size());
    row.push_back(have ? eq.spectrum.eigenvalues[i].real()
                       : std::numeric_limits<double>::quiet_NaN());
    row.push_back(have ? eq.spectrum.eigenvalues[i].imag()
                       : std::numeric_limits<double>::quiet_NaN());
  }
  return row;
}

std::vector<double> ParseValues(const std::string& what, const std::string& text) {
  std::vector<double> values;
  const std::vector<std::string> range = cli::Split(text, ':');
  if (range.size() == 3) {
    const double a = cli::ParseNumber(what + " start", range[0]);
    const double b = cli::ParseNumber(what + " end", range[1]);
    const long n = cli::ParseCount(what + " count", range[2]);
    if (n < 1 || n > 1000000)
      throw cli::UsageError(what + ": count must be 1 .. 1000000, got " + range[2]);
    for (long i = 0; i < n; ++i)
      values.push_back(n == 1 ? a : a + (b - a) * static_cast<double>(i) / (n - 1));
    return values;
  }
  if (range.size() != 1)
    throw cli::UsageError(what + ": '" + text + "' is neither START:END:COUNT nor a list");
  for (const std::string& item : cli::Split(text, ','))
    values.push_back(cli::ParseNumber(what, item));
  if (values.empty()) throw cli::UsageError(what + ": no values");
  return values;
}

ResultFormat ParseResultFormat(const std::string& text) {
  if (text == "json") return ResultFormat::kJson;
  if (text == "csv") return ResultFormat::kCsv;
  throw cli::UsageError("--format: '" + text + "', expected json or csv");
}

}  // namespace sleigh::analyze
