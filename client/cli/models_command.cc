// `sleigh-analyze models` and `sleighctl models`: the catalogue as JSON (ids, parameters with
// defaults, units and ranges, states with ranges), and "limits": the range of every goal field,
// instance limit, tolerance and world rate a server accepts (models/limits.h).
// "scaled_params" lists a model's alternative (scaled) parameter set, empty for most models;
// "scaled_note" says how it maps to "params".
#include <nlohmann/json.hpp>

#include "sleigh/cli/models_command.h"
#include "sleigh/models/limits.h"
#include "sleigh/models/model.h"

namespace sleigh::cli {
namespace {

// Every parameter and state entry: [-1e6, 1e6] in its unit (a model's sign rules inside it).
nlohmann::json Envelope() {
  return nlohmann::json::array({-models::kMaxMagnitude, models::kMaxMagnitude});
}

nlohmann::json LimitsJson() {
  nlohmann::json out = nlohmann::json::array();
  for (const models::Limit* l : models::kLimits)
    out.push_back({{"name", l->name},
                   {"unit", l->unit},
                   {"range", {l->min, l->max}},
                   {"min_exclusive", l->min_exclusive},
                   {"description", l->description}});
  return out;
}

nlohmann::json CoordinatesJson(const std::vector<models::Coordinate>& coords, const char* kind) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : coords)
    out.push_back({{"name", c.name},
                   {"unit", c.unit},
                   {"kind", kind},
                   {"periodic", c.periodic},
                   {"range", Envelope()},
                   {"description", c.description}});
  return out;
}

}  // namespace

std::string ModelsCommand(ArgScanner& args) {
  if (!args.done()) throw UsageError("models takes no arguments, got '" + args.Next() + "'");
  nlohmann::json models = nlohmann::json::array();
  for (const models::ModelInfo& info : models::Catalogue()) {
    auto specs_json = [](const std::vector<models::ParamSpec>& specs) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& p : specs)
        out.push_back({{"name", p.name},
                       {"unit", p.unit},
                       {"default", p.default_value},
                       {"range", Envelope()},
                       {"description", p.description}});
      return out;
    };
    nlohmann::json state = CoordinatesJson(info.q, "coordinate");
    for (auto& v : CoordinatesJson(info.v, "velocity")) state.push_back(v);
    models.push_back(
        {{"id", info.id},
         {"summary", info.summary},
         {"reference", info.reference},
         {"closed_form", info.has_closed_form},
         {"input", info.input.empty() ? nlohmann::json(nullptr) : nlohmann::json(info.input)},
         {"params", specs_json(info.params)},
         {"scaled_params", specs_json(info.scaled_params)},
         {"scaled_note",
          info.scaled_note.empty() ? nlohmann::json(nullptr) : nlohmann::json(info.scaled_note)},
         {"state", state}});
  }
  return nlohmann::json{{"models", models}, {"limits", LimitsJson()}}.dump(2) + "\n";
}

}  // namespace sleigh::cli
