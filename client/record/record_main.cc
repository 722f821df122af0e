// sleigh-record: the chosen topics of a DDS domain, as they arrive, into an MCAP file that
// Foxglove and the MCAP tools open (layout: sleigh/record/recording.h; README.md here).
#include <unistd.h>

#include <sys/stat.h>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "program.h"
#include "recorder.h"
#include "sleigh/protocol/version.h"
#include "sleigh/record/mcap_writer.h"
#include "sleigh/record/recording.h"

namespace {

using namespace sleigh::record;

std::string Join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

// The topics of --topics ("all" or short names); throws CLI::ValidationError for an unknown one.
std::vector<const RecordedTopic*> ChosenTopics(const std::vector<std::string>& names) {
  std::vector<std::string> chosen = names;
  if (chosen.size() == 1 && chosen[0] == "all") chosen = RecordableTopics();
  std::vector<const RecordedTopic*> out;
  for (const auto& n : chosen) {
    const RecordedTopic* t = FindTopic(n);
    if (t == nullptr)
      throw CLI::ValidationError(
          "--topics", "unknown topic '" + n + "' (" + Join(RecordableTopics(), ", ") + ", or all)");
    for (const RecordedTopic* seen : out)
      if (seen == t) throw CLI::ValidationError("--topics", "topic '" + n + "' named twice");
    out.push_back(t);
  }
  return out;
}

// One line: elapsed, messages in the file (and their rate), bytes (and rate), chunks, losses.
// On a terminal it is rewritten in place; otherwise one line per period.
class ProgressLine {
 public:
  ProgressLine() : tty_(isatty(STDERR_FILENO) == 1) {}
  void Print(const RecorderProgress& p) {
    const double dt = p.elapsed - last_.elapsed;
    const double rate = dt > 0 ? (p.written.messages - last_.written.messages) / dt : 0.0;
    const double byte_rate = dt > 0 ? (p.written.bytes - last_.written.bytes) / dt : 0.0;
    std::fprintf(
        stderr,
        "%ssleigh-record: %.1f s  %llu messages (%.0f/s)  %s (%s/s)  %u chunks  lost %llu%s",
        tty_ ? "\r" : "", p.elapsed, static_cast<unsigned long long>(p.written.messages), rate,
        Bytes(static_cast<double>(p.written.bytes)).c_str(), Bytes(byte_rate).c_str(),
        p.written.chunks, static_cast<unsigned long long>(p.lost), tty_ ? "\033[K" : "\n");
    std::fflush(stderr);
    last_ = p;
  }
  void End() {  // ends a line rewritten in place
    if (tty_ && last_.elapsed > 0 && !ended_) std::fputc('\n', stderr);
    ended_ = true;
  }

 private:
  bool tty_;
  bool ended_ = false;
  RecorderProgress last_;
};

bool IsRegularFile(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Records sleigh's DDS topics as they arrive into an MCAP file (omgidl schemas, CDR "
      "messages).",
      "sleigh-record");
  AddVersion(app);
  int domain = 0;
  std::vector<std::string> topics = DefaultTopics();
  double duration = -1.0, chunk_period = 0.5, progress = 1.0, chunk_mb = 4.0;
  std::string compression = "none", path;
  bool force = false;
  app.add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 230));
  app.add_option("--topics", topics,
                 "topics to record: " + Join(RecordableTopics(), ",") + " or all")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--duration", duration,
                 "stop after this many seconds (default: until SIGINT/SIGTERM)")
      ->check(CLI::PositiveNumber);
  app.add_option("--compression", compression, "chunk compression")
      ->check(CLI::IsMember({"none", "zstd", "lz4"}))
      ->capture_default_str();
  app.add_option("--chunk-period", chunk_period,
                 "close a chunk when its first message is this old [s]: what a crash can lose")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  app.add_option("--chunk-size", chunk_mb, "or when it holds this many megabytes")
      ->check(CLI::Range(0.01, 1024.0))
      ->capture_default_str();
  app.add_option("--progress", progress, "seconds between progress lines on stderr (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--force", force, "overwrite FILE if it exists");
  app.add_option("FILE", path, "the MCAP file to write")->required();
  app.footer(
      "Exit status: 0 recorded and closed, 1 a write or DDS failure (the file keeps its complete "
      "chunks),\n"
      "2 bad arguments.");
  if (auto status = Parse(app, argc, argv)) return *status;

  std::vector<const RecordedTopic*> chosen;
  try {
    chosen = ChosenTopics(topics);
    if (!force && IsRegularFile(path))
      throw CLI::ValidationError("FILE", "'" + path + "' exists (--force overwrites it)");
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "sleigh-record: error: %s\n", e.what());
    return 2;
  }

  ProgressLine line;
  try {
    WriterOptions options;
    options.compression = ParseCompression(compression);
    options.chunk_period_ns = static_cast<uint64_t>(chunk_period * 1e9);
    options.chunk_bytes = static_cast<size_t>(chunk_mb * 1e6);
    options.library = std::string("sleigh-record ") + sleigh::protocol::kVersion;
    FileSink file(path);               // an unwritable path fails here, before DDS starts
    McapWriter writer(file, options);  // and a full disk here: the header is written at once
    InstallStopSignals();
    Recorder recorder(domain, chosen, writer);
    std::vector<std::string> names;
    for (const RecordedTopic* t : chosen) names.push_back(t->short_name);
    std::fprintf(
        stderr,
        "sleigh-record: recording %s from DDS domain %d into %s (%s, chunks of at most %g s)\n",
        Join(names, ", ").c_str(), domain, path.c_str(), compression.c_str(), chunk_period);
    recorder.Run(g_stop, duration, progress, [&](const RecorderProgress& p) { line.Print(p); });
    line.End();
    file.Close();
    const RecorderProgress& t = recorder.totals();
    std::string counts;
    for (const auto& [topic, n] : t.per_topic)
      counts += (counts.empty() ? "" : ", ") + topic + " " + std::to_string(n);
    std::fprintf(
        stderr, "sleigh-record: wrote %s: %llu messages in %u chunks, %s, %.1f s, lost %llu (%s)\n",
        path.c_str(), static_cast<unsigned long long>(t.written.messages), t.written.chunks,
        Bytes(static_cast<double>(t.written.bytes)).c_str(), t.elapsed,
        static_cast<unsigned long long>(t.lost), counts.c_str());
    return 0;
  } catch (const std::exception& e) {
    line.End();
    std::fprintf(stderr, "sleigh-record: error: %s\n", e.what());
    return 1;
  }
}
