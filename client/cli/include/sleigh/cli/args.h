// Command-line parsing shared by the programs: numbers, k=v lists, option scanning. Errors are
// UsageError with one line that names the option. (Goals and torques have a grammar of their
// own: sleigh/control/goal_grammar.h.)
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "sleigh/models/params.h"

namespace sleigh::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A finite number; `what` names the option in the message.
double ParseNumber(const std::string& what, const std::string& text);
// A non-negative integer.
long ParseCount(const std::string& what, const std::string& text);

// "k=v[,k=v...]" merged into *out; a repeated key is an error.
void ParseAssignments(const std::string& what, const std::string& text, models::ParamMap* out);

std::vector<std::string> Split(const std::string& text, char separator);

// Walks argv[first..argc).
class ArgScanner {
 public:
  ArgScanner(int argc, char** argv, int first) : args_(argv + first, argv + argc) {}
  bool done() const { return pos_ >= args_.size(); }
  const std::string& Next() { return args_.at(pos_++); }
  // The value following `option`; UsageError if there is none.
  const std::string& Value(const std::string& option) {
    if (done()) throw UsageError(option + " needs a value");
    return Next();
  }

 private:
  std::vector<std::string> args_;
  size_t pos_ = 0;
};

}  // namespace sleigh::cli
