// What sleigh-record and sleigh-replay share as programs: CLI11 parsing with one-line errors
// (exit 2) and --version, and SIGINT/SIGTERM turned into a flag that their loops poll.
#pragma once

#include <CLI/CLI.hpp>

#include <atomic>
#include <optional>
#include <string>

namespace sleigh::record {

// Adds --version ("NAME VERSION") to the program's App.
void AddVersion(CLI::App& app);

// nullopt: go on; otherwise the exit status (0 after --help or --version; 2 after a usage error,
// printed as one line "NAME: error: ..." on stderr).
std::optional<int> Parse(CLI::App& app, int argc, char** argv);

// Set by SIGINT or SIGTERM once InstallStopSignals ran (the handler only sets it).
extern std::atomic<bool> g_stop;
void InstallStopSignals();

// "12.3 MB", "512 kB", "87 B" (SI units).
std::string Bytes(double n);

}  // namespace sleigh::record
