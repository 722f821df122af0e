// sleigh-replay: a recording of sleigh-record published again on DDS with its recorded timing, so
// that sleighctl echo/watch/list/events (and every client) show a past run as if it were live.
#include <cstdio>
#include <exception>
#include <string>

#include "program.h"
#include "replayer.h"
#include "sleigh/record/mcap_reader.h"

int main(int argc, char** argv) {
  using namespace sleigh::record;
  CLI::App app(
      "Publishes a sleigh-record recording's state, clock, catalogue and events on DDS with the "
      "recorded\n"
      "timing, and answers LIST requests as the recorded servers did.",
      "sleigh-replay");
  AddVersion(app);
  int domain = 0;
  double rtf = 1.0;
  bool loop = false;
  std::string path;
  app.add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 230));
  app.add_option("--rtf", rtf, "replay speed: recorded seconds per wall second")
      ->check(CLI::Range(1e-3, 1e3))
      ->capture_default_str();
  app.add_flag("--loop", loop, "start again at the end, until SIGINT/SIGTERM");
  app.add_option("FILE", path, "an MCAP file written by sleigh-record")
      ->required()
      ->check(CLI::ExistingFile);
  app.footer(
      "Run it on a domain where the recorded servers do not run. Exit status: 0 played, 1 an "
      "unreadable\n"
      "file or a DDS failure, 2 bad arguments.");
  if (auto status = Parse(app, argc, argv)) return *status;

  try {
    const auto summary = ReadSummary(path);
    InstallStopSignals();
    Replayer replay(path, domain, rtf);
    if (summary)
      std::fprintf(
          stderr,
          "sleigh-replay: %s: %llu messages over %.1f s; publishing on DDS domain %d at %g x%s\n",
          path.c_str(), static_cast<unsigned long long>(summary->message_count),
          static_cast<double>(summary->end_time - summary->start_time) * 1e-9, domain, rtf,
          loop ? ", looping" : "");
    else
      std::fprintf(
          stderr,
          "sleigh-replay: %s has no summary (its recorder was stopped short): playing it up to "
          "its last complete chunk on DDS domain %d at %g x%s\n",
          path.c_str(), domain, rtf, loop ? ", looping" : "");
    replay.Run(g_stop, loop);
    const ReplayTotals& t = replay.totals();
    std::fprintf(
        stderr,
        "sleigh-replay: published %llu samples in %llu pass%s of %.1f s (%llu messages not "
        "replayed%s)\n",
        static_cast<unsigned long long>(t.published), static_cast<unsigned long long>(t.passes),
        t.passes == 1 ? "" : "es", t.recorded_seconds, static_cast<unsigned long long>(t.skipped),
        t.undecodable ? (", " + std::to_string(t.undecodable) + " undecodable").c_str() : "");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-replay: error: %s\n", e.what());
    return 1;
  }
}
