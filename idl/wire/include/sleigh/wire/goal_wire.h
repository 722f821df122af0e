// control::Goal <-> the IDL GoalSpec union, shared by the DDS adapters of sleighd and of the
// client library (the only code besides them that includes the generated header).
#pragma once

#include <cstring>
#include <string>
#include <vector>

#include "sleigh.h"
#include "sleigh/control/goal.h"
#include "sleigh/models/params.h"
#include "sleigh/protocol/text.h"

namespace sleigh::wire {

// A GoalSpec and the storage its waypoint sequence points into. Fill with ToWire and do not
// copy or move it afterwards (spec.path.shape points at `points`).
struct WireGoal {
  sleigh_GoalSpec spec{};
  std::vector<sleigh_Point2> points;
};

// Throws std::invalid_argument when a waypoint path has more points than the IDL bound.
void ToWire(const control::Goal& goal, WireGoal* out);

// Throws std::invalid_argument for a discriminant this version does not know. Field values are
// not validated here (control::MakeController does that).
control::Goal FromWire(const sleigh_GoalSpec& spec);

// NUL-terminated copy into a bounded IDL string of `capacity` bytes (the bound + 1); longer
// text is cut on a UTF-8 character boundary.
inline void CopyBounded(char* out, size_t capacity, const std::string& text) {
  const size_t n = protocol::Utf8PrefixLength(text, capacity - 1);
  std::memcpy(out, text.data(), n);
  out[n] = '\0';
}
template <size_t N>
void CopyBounded(char (&out)[N], const std::string& text) {
  CopyBounded(out, N, text);
}

// Name-value pairs: a ParamMap to storage for a NamedValues sequence (at most 32 entries are
// sent; the caller checks the size), and back. A name given twice throws std::invalid_argument
// naming the list and the name ("params.m: given twice"); `list` is the request field.
std::vector<sleigh_NamedValue> ToWire(const models::ParamMap& values);
models::ParamMap FromWire(const sleigh_NamedValues& values, const std::string& list);
inline sleigh_NamedValues View(std::vector<sleigh_NamedValue>& storage) {
  return {static_cast<uint32_t>(storage.size()), static_cast<uint32_t>(storage.size()),
          storage.data(), false};
}

}  // namespace sleigh::wire
