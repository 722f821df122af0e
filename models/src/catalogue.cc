#include <cmath>

#include "factories.h"
#include "sleigh/models/chaplygin.h"
#include "sleigh/models/compliant.h"
#include "sleigh/models/elastic_rotor.h"
#include "sleigh/models/kresling.h"
#include "sleigh/models/limits.h"
#include "sleigh/models/one_link.h"
#include "sleigh/models/passive_rotor.h"
#include "sleigh/models/two_link.h"
#include "sleigh/models/viscous.h"

namespace sleigh::models {
namespace internal {

const std::vector<CatalogueEntry>& Entries() {
  static const std::vector<CatalogueEntry> entries{
      {&ChaplyginSystem::Info, &MakeSystemModel<ChaplyginSystem>},
      {&ViscousSystem::Info, &MakeSystemModel<ViscousSystem>},
      {&PassiveRotorSystem::Info, &MakeScaledSystemModel<PassiveRotorSystem>},
      {&ElasticRotorSystem::Info, &MakeScaledSystemModel<ElasticRotorSystem>},
      {&TwoLinkSystem::Info, &MakeSystemModel<TwoLinkSystem>},
      {&OneLinkSystem::Info, &MakeSystemModel<OneLinkSystem>},
      {&CompliantSystem::Info, &MakeSystemModel<CompliantSystem>, &SystemWells<CompliantSystem>},
      {&KreslingSystem::Info, &MakeSystemModel<KreslingSystem>, &SystemWells<KreslingSystem>},
  };
  return entries;
}

}  // namespace internal

const char* ToString(EvalPath path) {
  return path == EvalPath::kClosedForm ? "closed_form" : "engine";
}

const std::vector<ModelInfo>& Catalogue() {
  static const std::vector<ModelInfo> infos = [] {
    std::vector<ModelInfo> out;
    for (const auto& e : internal::Entries()) out.push_back(e.info());
    return out;
  }();
  return infos;
}

std::unique_ptr<Model> MakeModel(const std::string& id, const ParamMap& params, EvalPath path,
                                 bool allow_fallback) {
  // The catalogue's envelope first (limits.h): m = 1e300 passed every model's sign rule.
  for (const auto& [name, value] : params) RequireMagnitude(name, value);
  std::string known;
  for (const auto& e : internal::Entries()) {
    const ModelInfo& info = e.info();
    if (info.id == id) {
      if (path == EvalPath::kClosedForm && !info.has_closed_form && allow_fallback)
        path = EvalPath::kEngine;
      return e.make(params, path);
    }
    known += (known.empty() ? "" : ", ") + info.id;
  }
  throw ParameterError("model", "unknown model '" + id + "'; known models are " + known);
}

std::optional<Wells> ShapeWells(const Model& model) {
  for (const auto& e : internal::Entries())
    if (e.info().id == model.info().id) return e.wells != nullptr ? e.wells(model) : std::nullopt;
  return std::nullopt;
}

int Model::IndexOf(const std::string& name) const {
  const ModelInfo& i = info();
  for (size_t k = 0; k < i.q.size(); ++k)
    if (i.q[k].name == name) return static_cast<int>(k);
  for (size_t k = 0; k < i.v.size(); ++k)
    if (i.v[k].name == name) return static_cast<int>(i.q.size() + k);
  return -1;
}

std::vector<std::string> Model::StateNames() const {
  std::vector<std::string> names;
  for (const auto& c : info().q) names.push_back(c.name);
  for (const auto& c : info().v) names.push_back(c.name);
  return names;
}

std::vector<double> InitialState(const Model& model, const ParamMap& overrides) {
  std::vector<double> x0 = model.DefaultInitialState();
  for (const auto& [name, value] : overrides) {
    const int i = model.IndexOf(name);
    if (i < 0) {
      std::string known;
      for (const auto& n : model.StateNames()) known += (known.empty() ? "" : ", ") + n;
      throw ParameterError(
          name, "not a state of model '" + model.info().id + "'; its states are " + known);
    }
    if (!std::isfinite(value)) throw ParameterError(name, "initial value must be finite");
    RequireMagnitude(name, value);  // limits.h: u = 1e300 faulted at once with CV_ILL_INPUT
    x0[i] = value;
  }
  return x0;
}

double WrapAngle(double angle) {
  double a = std::remainder(angle, 2.0 * M_PI);  // in [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

}  // namespace sleigh::models
