// Sequences of bounded names between std::vector<std::string> and the IDL (private to the
// translators).
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "sleigh/wire/raw_enum.h"
#include "sleigh/wire/translate.h"

namespace sleigh::wire::detail {

// A bounded sequence of bounded strings pointing into `storage` (at most `bound` entries).
template <class Seq, class Storage>
Seq NamesView(const std::vector<std::string>& from, size_t bound, Storage* storage) {
  storage->resize(std::min(from.size(), bound));
  for (size_t k = 0; k < storage->size(); ++k)
    CopyBounded((*storage)[k].data(), (*storage)[k].size(), from[k]);
  const auto n = static_cast<uint32_t>(storage->size());
  using Element = std::remove_pointer_t<decltype(Seq{}._buffer)>;
  return {n, n, reinterpret_cast<Element*>(storage->data()), false};
}

template <class Seq>
std::vector<std::string> Names(const Seq& seq) {
  std::vector<std::string> out;
  out.reserve(seq._length);
  for (uint32_t i = 0; i < seq._length; ++i) out.emplace_back(seq._buffer[i]);
  return out;
}

inline models::ParamMap Values(const sleigh_NamedValues& values) {
  models::ParamMap out;
  for (uint32_t k = 0; k < values._length; ++k)
    out[values._buffer[k].name] = values._buffer[k].value;
  return out;
}

// At most the IDL's 32 entries.
inline sleigh_NamedValues ValuesView(const models::ParamMap& in,
                                     std::vector<sleigh_NamedValue>* storage) {
  *storage = ToWire(in);
  storage->resize(std::min<size_t>(storage->size(), 32));
  return View(*storage);
}

}  // namespace sleigh::wire::detail
