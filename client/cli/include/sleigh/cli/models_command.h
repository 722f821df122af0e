// The model catalogue as JSON (ids, summaries, parameters with defaults and units, states),
// what `sleigh-analyze models` and `sleighctl models` print.
#pragma once

#include <string>

#include "sleigh/cli/args.h"

namespace sleigh::cli {

// Takes no arguments (UsageError otherwise); returns the whole text, ending in a newline.
std::string ModelsCommand(ArgScanner& args);

}  // namespace sleigh::cli
