// Fuzz target: the command-line parsing the programs share (sleigh/cli/args.h: numbers, counts,
// k=v lists, option scanning) and `models`, driven as sleighctl's option loops drive them.
// Input: argv, the arguments separated by NUL bytes. An argument that is not one of the options
// below is handed to every parser, so raw text reaches them without the option name.
// Findings: a sanitizer report; an exception other than UsageError; a parser that returns what
// its header excludes (a number that is not finite, a negative count, an empty name, a split that
// does not join back to its text).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sleigh/cli/args.h"
#include "sleigh/cli/models_command.h"

namespace {

namespace cli = sleigh::cli;

[[noreturn]] void Finding(const std::string& what) {
  std::fprintf(stderr, "finding: %s\n", what.c_str());
  std::abort();
}

void CheckNumber(const std::string& text) {
  if (!std::isfinite(cli::ParseNumber("--n", text)))
    Finding("ParseNumber returned a non-finite number");
}
void CheckCount(const std::string& text) {
  if (cli::ParseCount("--count", text) < 0) Finding("ParseCount returned a negative count");
}
void CheckAssignments(const std::string& text) {
  sleigh::models::ParamMap values;
  cli::ParseAssignments("--param", text, &values);
  for (const auto& [name, value] : values) {
    if (name.empty()) Finding("ParseAssignments returned an empty name");
    if (!std::isfinite(value)) Finding("ParseAssignments returned a non-finite value");
  }
}
void CheckSplit(const std::string& text) {
  std::string joined;
  const std::vector<std::string> parts = cli::Split(text, ',');
  for (size_t i = 0; i < parts.size(); ++i) joined += (i == 0 ? "" : ",") + parts[i];
  if (joined != text) Finding("Split does not join back to its text");
}

template <class F>
void Refusable(F f) {
  try {
    f();
  } catch (const cli::UsageError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> args{"sleighctl"};
  std::string current;
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == '\0') {
      args.push_back(current);
      current.clear();
    } else {
      current.push_back(static_cast<char>(data[i]));
    }
  }
  args.push_back(current);
  if (args.size() > 64) return 0;  // a shell passes more, but the parsers see one at a time
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());

  cli::ArgScanner scanner(static_cast<int>(argv.size()), argv.data(), 1);
  Refusable([&] {
    while (!scanner.done()) {
      const std::string a = scanner.Next();
      if (a == "--n")
        CheckNumber(scanner.Value(a));
      else if (a == "--count")
        CheckCount(scanner.Value(a));
      else if (a == "--param")
        CheckAssignments(scanner.Value(a));
      else if (a == "--split")
        CheckSplit(scanner.Value(a));
      else if (a == "models")
        (void)cli::ModelsCommand(scanner);
      else {
        Refusable([&] { CheckNumber(a); });
        Refusable([&] { CheckCount(a); });
        Refusable([&] { CheckAssignments(a); });
        CheckSplit(a);
      }
    }
  });
  return 0;
}
