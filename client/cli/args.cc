#include "args.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace sleigh::cli {

double ParseNumber(const std::string& what, const std::string& text) {
  if (text.empty()) throw UsageError(what + ": empty value, expected a number");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE)
    throw UsageError(what + ": '" + text + "' is not a number");
  if (!std::isfinite(v)) throw UsageError(what + ": '" + text + "' is not finite");
  return v;
}

long ParseCount(const std::string& what, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE || v < 0)
    throw UsageError(what + ": '" + text + "' is not a non-negative integer");
  return v;
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string current;
  for (char ch : text) {
    if (ch == separator) {
      parts.push_back(current);
      current.clear();
    } else {
      current += ch;
    }
  }
  parts.push_back(current);
  return parts;
}

void ParseAssignments(const std::string& what, const std::string& text, models::ParamMap* out) {
  for (const std::string& item : Split(text, ',')) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError(what + ": '" + item + "' is not of the form name=value");
    const std::string key = item.substr(0, eq);
    if (out->count(key) != 0) throw UsageError(what + ": '" + key + "' given twice");
    (*out)[key] = ParseNumber(what + " " + key, item.substr(eq + 1));
  }
}

control::PeriodicTorque ParseTorque(const std::string& text, const std::string& option) {
  control::PeriodicTorque torque;
  if (text == "none") return torque;
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (kind != "periodic" && kind != "constant")
    throw UsageError(option + ": unknown kind '" + kind + "', expected periodic:..., constant:tau=V or none");
  for (const std::string& item : Split(rest, ',')) {
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw UsageError(option + ": '" + item + "' is not name=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (kind == "constant") {
      if (key != "tau") throw UsageError(option + " constant: unknown field '" + key + "', expected tau");
      torque.tau0 = ParseNumber(option + " tau", value);
    } else if (key == "A") {
      torque.A = ParseNumber(option + " A", value);
    } else if (key == "Omega") {
      torque.Omega = ParseNumber(option + " Omega", value);
    } else if (key == "tau0") {
      torque.tau0 = ParseNumber(option + " tau0", value);
    } else if (key == "phi") {
      torque.phi = ParseNumber(option + " phi", value);
    } else if (key == "phase") {
      if (value == "sin") torque.wave = control::Wave::kSin;
      else if (value == "cos") torque.wave = control::Wave::kCos;
      else throw UsageError(option + " phase: '" + value + "', expected sin or cos");
    } else {
      throw UsageError(option + ": unknown field '" + key + "', expected A, Omega, tau0, phi, phase");
    }
  }
  try {
    control::Validate(torque);
  } catch (const models::ParameterError& e) {
    throw UsageError(std::string(option + ": ") + e.what());
  }
  return torque;
}

}  // namespace sleigh::cli
