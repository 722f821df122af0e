#include "program.h"

#include <signal.h>

#include <cstdio>

#include "sleigh/protocol/version.h"

namespace sleigh::record {

std::atomic<bool> g_stop{false};

namespace {
extern "C" void OnStopSignal(int) { g_stop = true; }
}  // namespace

void AddVersion(CLI::App& app) {
  app.set_version_flag("--version", app.get_name() + " " + protocol::kVersion);
}

std::optional<int> Parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s\n", app.get_name().c_str(), e.what());
    return 2;
  }
}

void InstallStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string Bytes(double n) {
  char buf[32];
  if (n >= 1e9)
    std::snprintf(buf, sizeof buf, "%.2f GB", n / 1e9);
  else if (n >= 1e6)
    std::snprintf(buf, sizeof buf, "%.1f MB", n / 1e6);
  else if (n >= 1e3)
    std::snprintf(buf, sizeof buf, "%.0f kB", n / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%.0f B", n);
  return buf;
}

}  // namespace sleigh::record
