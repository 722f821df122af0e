// Internal: one factory per catalogue entry, defined next to each model's tables.
#pragma once

#include <memory>

#include "sleigh/models/model.h"
#include "sleigh/models/system_model.h"

namespace sleigh::models::internal {

using Factory = std::unique_ptr<Model> (*)(const ParamMap&, EvalPath);

struct CatalogueEntry {
  const ModelInfo& (*info)();
  Factory make;
  // Bistable models only: the two wells for the model's current parameters.
  std::optional<Wells> (*wells)(const Model&) = nullptr;
};

// Default factory: parameters by field name, validated by the model.
template <class System>
std::unique_ptr<Model> MakeSystemModel(const ParamMap& values, EvalPath path) {
  return std::make_unique<SystemModel<System>>(System::Table().Apply(values), path);
}

// Wells of a bistable System: its static ShapeWells(const Params&) on the model's parameters.
template <class System>
std::optional<Wells> SystemWells(const Model& model) {
  return System::ShapeWells(System::Table().Apply(model.Params()));
}

// Factory for models that also accept a scaled parameter set (ModelInfo::scaled_params). The
// System supplies, besides the default factory's needs:
//   ScaledParams, ScaledTable()            the scaled set and its field table
//   ValidateScaled(s)                      throws ParameterError naming the scaled field
//   FromScaled(s)                          Params with the fields the scaled set determines
//   ReplacedByScaled(name)                 true for the physical fields FromScaled sets
// Which set the user means is decided by the names that belong only to the scaled table: if one
// is given, the scaled set is used, names in both tables count as scaled, and a physical name
// the scaled set replaces is an error (mixing). Physical names it does not replace (dissipation,
// spring constants) apply on top in either case. Without a scaled-only name everything is
// physical, exactly as MakeSystemModel.
template <class System>
std::unique_ptr<Model> MakeScaledSystemModel(const ParamMap& values, EvalPath path) {
  const auto& physical_table = System::Table();
  const auto& scaled_table = System::ScaledTable();
  ParamMap physical, scaled;
  std::string scaled_only;  // first scaled-only name given, for messages
  for (const auto& [name, value] : values) {
    const bool in_physical = physical_table.Find(name) != nullptr;
    const bool in_scaled = scaled_table.Find(name) != nullptr;
    if (!in_physical && !in_scaled)
      throw ParameterError(name, "unknown; known parameters are " + physical_table.Names() +
                                     " or the scaled set " + scaled_table.Names());
    if (in_scaled) scaled[name] = value;
    if (in_physical) physical[name] = value;
    if (in_scaled && !in_physical && scaled_only.empty()) scaled_only = name;
  }
  if (scaled_only.empty())
    return std::make_unique<SystemModel<System>>(physical_table.Apply(physical), path);
  ParamMap shared;
  for (const auto& [name, value] : physical) {
    if (scaled_table.Find(name) != nullptr) continue;  // in both tables: taken as scaled
    if (System::ReplacedByScaled(name))
      throw ParameterError(name, "cannot be combined with the scaled parameter '" + scaled_only +
                                     "'; give either the physical set (" + physical_table.Names() +
                                     ") or the scaled set (" + scaled_table.Names() + ")");
    shared[name] = value;
  }
  const typename System::ScaledParams s = scaled_table.Apply(scaled);
  System::ValidateScaled(s);
  return std::make_unique<SystemModel<System>>(physical_table.Apply(shared, System::FromScaled(s)),
                                               path);
}

// The entries, in catalogue order (catalogue.cc).
const std::vector<CatalogueEntry>& Entries();

}  // namespace sleigh::models::internal
