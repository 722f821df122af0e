// Compile-time list of the catalogue's System types with a closed form, for code that needs the
// static types (benchmarks over bare CVODE loops, typed tests). The runtime catalogue is
// Catalogue() / MakeModel() in model.h.
#pragma once

#include <string>

#include "sleigh/models/chaplygin.h"
#include "sleigh/models/elastic_rotor.h"
#include "sleigh/models/one_link.h"
#include "sleigh/models/passive_rotor.h"
#include "sleigh/models/two_link.h"
#include "sleigh/models/viscous.h"

namespace sleigh::models {

template <class T>
struct SystemTag {
  using type = T;
};

// Calls f(id, SystemTag<System>{}) for every System whose reduced equations are printed.
template <class F>
void ForEachClosedFormSystem(F&& f) {
  f(std::string("chaplygin"), SystemTag<ChaplyginSystem>{});
  f(std::string("viscous"), SystemTag<ViscousSystem>{});
  f(std::string("passive_rotor"), SystemTag<PassiveRotorSystem>{});
  f(std::string("elastic_rotor"), SystemTag<ElasticRotorSystem>{});
  f(std::string("two_link"), SystemTag<TwoLinkSystem>{});
  f(std::string("one_link"), SystemTag<OneLinkSystem>{});
}

}  // namespace sleigh::models
