// Command-line parsing shared by sleigh-analyze and sleighctl: numbers, k=v lists, option
// scanning, and the torque grammar. Errors are UsageError with one line that names the option.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "sleigh/control/periodic.h"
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

// periodic:A=2,Omega=1[,tau0=0][,phi=0][,phase=sin|cos]  |  constant:tau=0.5  |  none
// `option` prefixes every message (e.g. "--torque", "--goal", "fleet[0].goal").
control::PeriodicTorque ParseTorque(const std::string& text, const std::string& option = "--torque");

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
