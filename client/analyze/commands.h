// The subcommands of sleigh-analyze. Each returns the complete output text (printed only when
// the command succeeds) and throws cli::UsageError / models::ParameterError for bad input or
// std::runtime_error when a computation fails.
#pragma once

#include <string>

#include "sleigh/cli/args.h"

namespace sleigh::analyze {

std::string SimulateCommand(cli::ArgScanner& args);
std::string HbCommand(cli::ArgScanner& args);
std::string TrackCommand(cli::ArgScanner& args);
std::string FitCommand(cli::ArgScanner& args);
std::string ExportCommand(
    cli::ArgScanner& args);  // export_command.cc: a sleigh-record recording's states
std::string PoincareCommand(cli::ArgScanner& args);
std::string LyapunovCommand(cli::ArgScanner& args);
std::string PsdCommand(cli::ArgScanner& args);
std::string EquilibriaCommand(cli::ArgScanner& args);
std::string ContinueCommand(cli::ArgScanner& args);
std::string SweepCommand(cli::ArgScanner& args);

}  // namespace sleigh::analyze
