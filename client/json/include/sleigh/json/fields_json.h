// The protocol types as JSON, field by field through their VisitFields (sleigh/protocol/types.h):
// the one printer of `sleighctl` (list, topic, events, controller) and of `sleigh-web`'s stream,
// so a field added to a protocol type reaches both without another list of fields.
//
// Numbers are rounded to 10 significant digits (%.10g, like sleigh-analyze) and printed as the
// shortest text for that value; non-finite numbers are null. Codes (modes, statuses, severities,
// event kinds, error codes) are their names; name-value lists are objects; goals are objects
// with their kind and their fields (GoalJson). No DDS here.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sleigh/control/goal.h"
#include "sleigh/models/params.h"
#include "sleigh/protocol/codes.h"

namespace sleigh::json {

using nlohmann::ordered_json;

// %.10g (nan, inf as printf prints them: for CSV).
std::string Num(double v);
// Rounded to 10 significant digits; null when not finite.
ordered_json JsonNum(double v);
// One line of JSON. Text from the wire (event texts, messages, names) may hold invalid UTF-8 (a
// server of another version, a foreign writer): replaced by U+FFFD instead of throwing.
std::string Dump(const ordered_json& j);

// A goal: {"kind": "path", "path": {"kind": "circle", "cx": .., "cy": .., "radius": ..,
// "clockwise": ..}, "speed": .., "lookahead": .., "Omega": .., "gain": .., "end": "stop"}; the
// names are those of the structs in sleigh/control/goal.h (unset values: null).
ordered_json GoalJson(const control::Goal& goal);

// A field of a protocol type as JSON.
inline ordered_json FieldJson(const std::string& v) { return v; }
inline ordered_json FieldJson(bool v) { return v; }
inline ordered_json FieldJson(double v) { return JsonNum(v); }
inline ordered_json FieldJson(uint32_t v) { return v; }
inline ordered_json FieldJson(uint64_t v) { return v; }
inline ordered_json FieldJson(const control::Goal& goal) { return GoalJson(goal); }
template <class Code, class = decltype(protocol::ToString(Code{}))>
ordered_json FieldJson(Code code) {
  return protocol::ToString(code);
}
inline ordered_json FieldJson(const std::vector<std::string>& v) { return v; }
ordered_json FieldJson(const std::vector<double>& v);
ordered_json FieldJson(const models::ParamMap& values);
ordered_json FieldJson(const std::vector<std::pair<std::string, double>>& values);

// Every field of a protocol type (its VisitFields), in wire order.
template <class T>
ordered_json FieldsJson(const T& value) {
  ordered_json j = ordered_json::object();
  T::VisitFields(value, [&](const char* name, const auto& field) { j[name] = FieldJson(field); });
  return j;
}

// The same JSON appended as text, without building the tree: for sleigh-web's frames (1000
// states, 200 kB, 20 times a second), where the tree and its number round trip cost two thirds
// of the program's CPU. Parses to the same values as FieldsJson (numbers as %.10g: the same
// 10 significant digits, not always the same shortest text); tests/web/web_json_test.cc.
void AppendJson(std::string* out, double v);
void AppendJson(std::string* out, const std::string& v);  // escaped as Dump escapes it
void AppendJson(std::string* out, bool v);
void AppendJson(std::string* out, uint64_t v);
inline void AppendJson(std::string* out, uint32_t v) { AppendJson(out, static_cast<uint64_t>(v)); }
template <class Code, class = decltype(protocol::ToString(Code{}))>
void AppendJson(std::string* out, Code code) {
  *out += '"';
  *out += protocol::ToString(code);  // names of [a-z_A-Z]: nothing to escape
  *out += '"';
}
template <class V, std::enable_if_t<!std::is_enum_v<V>, int> = 0>
void AppendJson(std::string* out, const V& v) {  // the rest (lists, goals): through the tree
  *out += Dump(FieldJson(v));
}
void AppendJson(std::string* out, const std::vector<double>& v);

template <class T>
void AppendFieldsJson(std::string* out, const T& value) {
  char sep = '{';
  T::VisitFields(value, [&](const char* name, const auto& field) {
    *out += sep;
    sep = ',';
    *out += '"';
    *out += name;  // C++ identifiers: nothing to escape
    *out += "\":";
    AppendJson(out, field);
  });
  *out += sep == '{' ? "{}" : "}";
}

}  // namespace sleigh::json
