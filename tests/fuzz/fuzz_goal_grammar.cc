// Fuzz target: the goal and torque grammar (sleigh/control/goal_grammar.h), the text of
// `sleighctl goal`, `sleigh-analyze track/simulate` and a config's "goal". Input: the text.
// Findings: a sanitizer report; an exception other than GoalSyntaxError; a parsed goal that
// control::Validate refuses (the header promises the result passes it).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sleigh/control/controller.h"
#include "sleigh/control/goal_grammar.h"
#include "sleigh/models/params.h"

namespace {

[[noreturn]] void Finding(const std::string& what) {
  std::fprintf(stderr, "finding: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sleigh::control::Goal goal = sleigh::control::ParseGoal(text, "--goal");
    try {
      sleigh::control::Validate(goal);
    } catch (const sleigh::models::ParameterError& e) {
      Finding(std::string("ParseGoal returned a goal Validate refuses: ") + e.what());
    }
  } catch (const sleigh::control::GoalSyntaxError&) {
  }
  try {
    (void)sleigh::control::ParseTorque(text, "--torque");
  } catch (const sleigh::control::GoalSyntaxError&) {
  }
  return 0;
}
