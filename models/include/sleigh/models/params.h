// Parameters of a model: typed structs with defaults, described by a table of fields so that
// generic code (the CLI, the server, the catalogue) can list, set and validate them by name.
//
// Every model has a plain `struct XParams { double m = 1.0; ... };` whose defaults are the
// dissertation's figure values, a `static const ParamTable<XParams>& Table()` listing each field
// with its unit, and a `Validate(const XParams&)` that throws ParameterError naming the field.
#pragma once

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace sleigh::models {

// A parameter (or initial-state entry) rejected at the edge. what() is one line that names it.
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(const std::string& name, const std::string& why)
      : std::invalid_argument("parameter '" + name + "': " + why), name_(name) {}
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

// Name -> value, as given by a user (command line, config, request).
using ParamMap = std::map<std::string, double>;

// Description of one scalar parameter, for listings and for generic setters.
struct ParamSpec {
  std::string name;  // as used on the command line and over DDS
  std::string unit;  // SI-style unit; "1" when dimensionless
  double default_value = 0.0;
  std::string description;  // one line, with the dissertation's symbol
};

// Field table of a parameter struct P: name, unit, description and member pointer.
template <class P>
struct ParamField {
  const char* name;
  const char* unit;
  const char* description;
  double P::*member;
};

template <class P>
class ParamTable {
 public:
  ParamTable(std::initializer_list<ParamField<P>> fields) : fields_(fields) {}

  const std::vector<ParamField<P>>& fields() const { return fields_; }

  // Specs with the defaults taken from a default-constructed P.
  std::vector<ParamSpec> Specs() const {
    const P defaults{};
    std::vector<ParamSpec> specs;
    for (const auto& f : fields_)
      specs.push_back({f.name, f.unit, defaults.*(f.member), f.description});
    return specs;
  }

  // Starts from `base` and overrides the named fields; an unknown name throws.
  P Apply(const ParamMap& values, P base = P{}) const {
    for (const auto& [name, value] : values) {
      const ParamField<P>* field = Find(name);
      if (field == nullptr) throw ParameterError(name, "unknown; known parameters are " + Names());
      base.*(field->member) = value;
    }
    return base;
  }

  ParamMap ToMap(const P& p) const {
    ParamMap out;
    for (const auto& f : fields_) out[f.name] = p.*(f.member);
    return out;
  }

  const ParamField<P>* Find(const std::string& name) const {
    for (const auto& f : fields_)
      if (name == f.name) return &f;
    return nullptr;
  }

  std::string Names() const {
    std::string s;
    for (const auto& f : fields_) s += (s.empty() ? "" : ", ") + std::string(f.name);
    return s;
  }

 private:
  std::vector<ParamField<P>> fields_;
};

// Shortest round-trip-ish text for a value in messages ("-1", "0.25", "1e-09").
inline std::string FormatValue(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

// Validation helpers: each throws ParameterError naming the parameter.
inline void RequireFinite(const char* name, double value) {
  if (!std::isfinite(value)) throw ParameterError(name, "must be finite");
}
inline void RequirePositive(const char* name, double value) {
  RequireFinite(name, value);
  if (!(value > 0.0)) throw ParameterError(name, "must be > 0, got " + FormatValue(value));
}
inline void RequireNonNegative(const char* name, double value) {
  RequireFinite(name, value);
  if (!(value >= 0.0)) throw ParameterError(name, "must be >= 0, got " + FormatValue(value));
}
// Every field of P must be finite (models call this first in Validate).
template <class P>
void RequireAllFinite(const ParamTable<P>& table, const P& p) {
  for (const auto& f : table.fields()) RequireFinite(f.name, p.*(f.member));
}

}  // namespace sleigh::models
