// Runs a sweep (models/include/sleigh/analysis/sweep.h) on every core: a pool of std::threads
// takes points from a shared counter, each point an independent simulation; rows go to the
// output file as they finish (one whole line per write, flushed), progress goes to stderr.
//
// The output file (CSV):
//   # sleigh-analyze sweep <signature>      the sweep's options, to refuse resuming another sweep
//   index,<axes>,ok,v_net,E_in,mu,turn_rate,...
//   rows, in completion order while running, sorted by index once every point is done.
// Resuming: when the file exists with the same signature, its complete rows are kept (a torn
// last line from a killed run is cut off) and only the missing points are computed. Each
// point's row depends only on the sweep and its index, so a resumed file ends up identical to
// an uninterrupted run's.
#pragma once

#include <string>

#include "sleigh/analysis/sweep.h"

namespace sleigh::analyze {

struct SweepRunOptions {
  int threads = 1;
  std::string out;                 // output file; empty: rows to stdout at the end (no resume)
  std::string signature;           // canonical text of the sweep's options
  double progress_interval = 2.0;  // [s] between progress lines on stderr; 0: none
};

// Returns what goes to stdout: the sorted CSV without --out, else a one-line JSON summary
// (points, computed, resumed, failed points, wall and CPU seconds, points per second, threads).
// Throws cli::UsageError when --out holds another sweep, std::runtime_error on I/O failures.
std::string RunSweep(const analysis::SweepSpec& spec, const SweepRunOptions& options);

}  // namespace sleigh::analyze
