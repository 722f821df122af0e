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

// The entries, in catalogue order (catalogue.cc).
const std::vector<CatalogueEntry>& Entries();

}  // namespace sleigh::models::internal
