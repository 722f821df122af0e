#include "sleigh/cli/args.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "sleigh/control/goal_grammar.h"

namespace sleigh::cli {

double ParseNumber(const std::string& what, const std::string& text) {
  try {
    return control::ParseNumber(what, text);
  } catch (const control::GoalSyntaxError& e) {
    throw UsageError(e.what());
  }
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
  return control::Split(text, separator);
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

}  // namespace sleigh::cli
