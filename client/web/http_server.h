// sleigh-web's HTTP side (cpp-httplib): the page, its stream and its commands.
//   GET  /                  the page (static/index.html), GET /static/FILE its other files
//   GET  /lib/dygraphs/...  the charting library, from Debian's libjs-dygraphs
//   GET  /api/stream[?focus=ID][&hz=N]   server-sent events (text/event-stream), in this order:
//        hello {version, domain, display_hz} (first only), catalogue [InstanceInfo..] (when it
//        changed), events [Event..] (new ones), frame {states, clocks, servers} (each display
//        frame, at most N per second), focus {id, controller, samples} (plots of ID)
//   GET  /api/snapshot[?focus=ID]        the same as one JSON object (for scripts)
//   POST /api/COMMAND                    commands.h, JSON in and out
// POSTs must be Content-Type application/json and, when the browser names an Origin, come from
// the page's own origin: a page of another site cannot drive the fleet through a browser that
// has this one open (a cross-origin JSON POST needs a preflight this server never allows).
#pragma once

#include <memory>
#include <string>

#include "fleet_feed.h"
#include "sleigh/client/client.h"

namespace sleigh::web {

struct WebOptions {
  std::string static_dir;  // empty: the embedded files
  std::string dygraphs_dir = "/usr/share/javascript/dygraphs";
  int domain = 0;
};

class WebServer {
 public:
  WebServer(client::Client& client, FleetFeed& feed, WebOptions options);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  // Binds host:port (port 0: any free port); returns the port, or -1 when it cannot bind.
  int Bind(const std::string& host, int port);
  // Serves until Stop() (from another thread or a signal's loop).
  void Run();
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sleigh::web
