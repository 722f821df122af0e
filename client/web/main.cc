// sleigh-web: the fleet live in a browser. Joins the DDS domain through the client library and
// serves one page on http://127.0.0.1:8080 (client/web/README.md). See --help.
#include <signal.h>

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "fleet_feed.h"
#include "http_server.h"
#include "sleigh/client/client.h"
#include "sleigh/protocol/version.h"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop = true; }  // only sets the flag main polls

struct Options {
  int domain = 0;
  std::string bind = "127.0.0.1";
  int port = 8080;
  double display_hz = 20.0;
  double timeout = 3.0;
  std::string static_dir;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace sleigh;
  Options o;
  CLI::App app{
      "sleigh-web: the fleet of every sleighd on a DDS domain, live in a browser: a map, plots of\n"
      "one instance, the clock, the event log and the controls. Serves http://BIND:PORT/ "
      "(loopback\n"
      "unless --bind says otherwise); DDS stays on the loopback-only configuration\n"
      "(CYCLONEDDS_URI, else the built-in one).",
      "sleigh-web"};
  app.set_version_flag("--version", protocol::kVersion);
  app.add_option("--domain", o.domain, "DDS domain id")
      ->check(CLI::Range(0, 230))
      ->capture_default_str();
  app.add_option("--bind", o.bind, "address to serve on")->capture_default_str();
  app.add_option("--port", o.port, "TCP port (0: any free port, printed)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--display-hz", o.display_hz, "frames per second sent to the browser")
      ->check(CLI::Range(0.5, 60.0))
      ->capture_default_str();
  app.add_option("--timeout", o.timeout, "per request to the server [s]")
      ->check(CLI::Range(0.1, 60.0))
      ->capture_default_str();
  app.add_option("--static-dir", o.static_dir,
                 "serve the page from this folder, not the copy built in")
      ->check(CLI::ExistingDirectory);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "sleigh-web: error: %s\n", e.what());
    return 2;
  }

  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  signal(SIGPIPE, SIG_IGN);  // a browser that leaves mid-frame is a failed write, not a signal
  try {
    client::ClientOptions co;
    co.domain = o.domain;
    co.timeout = std::chrono::milliseconds(static_cast<long>(o.timeout * 1000));
    client::Client client(co);
    web::FeedOptions fo;
    fo.display_hz = o.display_hz;
    web::FleetFeed feed(client, fo);
    web::WebOptions wo;
    wo.static_dir = o.static_dir;
    wo.domain = o.domain;
    web::WebServer server(client, feed, wo);
    const int port = server.Bind(o.bind, o.port);
    if (port < 0) {
      std::fprintf(stderr, "sleigh-web: error: cannot listen on %s:%d\n", o.bind.c_str(), o.port);
      return 1;
    }
    const std::string host = o.bind.find(':') != std::string::npos ? "[" + o.bind + "]" : o.bind;
    std::printf("sleigh-web: http://%s:%d/ (DDS domain %d)\n", host.c_str(), port, o.domain);
    std::fflush(stdout);
    std::thread http([&] { server.Run(); });
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    server.Stop();
    http.join();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-web: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
