#include "http_server.h"

#include <httplib.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "commands.h"
#include "sleigh/protocol/version.h"
#include "static_files.h"
#include "web_json.h"

namespace sleigh::web {
namespace {

using std::chrono::milliseconds;

// One server-sent event; nothing for empty data.
void AppendEvent(std::string* out, const char* name, const std::string& data) {
  if (data.empty()) return;
  *out += "event: ";
  *out += name;
  *out += "\ndata: ";
  *out += data;  // one line: the JSON has no newlines
  *out += "\n\n";
}

// The parts of an update in the order the page applies them: names before the states that use
// them, states before the plots.
std::string EventsOf(const Update& u) {
  std::string out;
  AppendEvent(&out, "catalogue", u.catalogue);
  AppendEvent(&out, "events", u.events);
  AppendEvent(&out, "frame", u.frame);
  AppendEvent(&out, "focus", u.focus);
  return out;
}

std::string SnapshotJson(const Update& u, const std::string& hello) {
  auto or_null = [](const std::string& s) { return s.empty() ? std::string("null") : s; };
  return "{\"hello\":" + hello + ",\"catalogue\":" + or_null(u.catalogue) +
         ",\"events\":" + or_null(u.events) + ",\"frame\":" + or_null(u.frame) +
         ",\"focus\":" + or_null(u.focus) + "}";
}

bool ReadFile(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  *out = s.str();
  return true;
}

}  // namespace

struct WebServer::Impl {
  client::Client& client;
  FleetFeed& feed;
  WebOptions options;
  httplib::Server http;

  Impl(client::Client& c, FleetFeed& f, WebOptions o) : client(c), feed(f), options(std::move(o)) {}

  std::string Hello() const {
    const nlohmann::ordered_json j = {{"version", protocol::kVersion},
                                      {"domain", options.domain},
                                      {"display_hz", feed.display_hz()}};
    return j.dump();
  }

  Cursor CursorOf(const httplib::Request& req) const {
    Cursor cursor;
    cursor.focus = req.get_param_value("focus");
    if (req.has_param("hz")) {
      const double hz = std::atof(req.get_param_value("hz").c_str());
      if (hz > 0.0 && hz < feed.display_hz()) cursor.pacer.emplace(1.0 / hz);
    }
    return cursor;
  }

  void ServeFile(const std::string& path, httplib::Response& res) const {
    std::string content;
    bool found = false;
    if (!options.static_dir.empty() && path.find("..") == std::string::npos) {
      found = ReadFile(options.static_dir + "/" + path, &content);
    } else {
      for (const auto& f : EmbeddedFiles())
        if (path == f.path) {
          content = std::string(f.content);
          found = true;
        }
    }
    if (!found) {
      res.status = 404;
      res.set_content("no file " + path + "\n", "text/plain");
      return;
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_content(content, MimeOf(path));
  }

  void Stream(const httplib::Request& req, httplib::Response& res) {
    auto cursor = std::make_shared<Cursor>(CursorOf(req));
    auto first = std::make_shared<bool>(true);
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider(
        "text/event-stream", [this, cursor, first](size_t, httplib::DataSink& sink) {
          std::string text;
          if (*first) {
            *first = false;
            text = "retry: 1000\n\n";  // the browser reconnects after 1 s when sleigh-web restarts
            AppendEvent(&text, "hello", Hello());
            text += EventsOf(feed.Hello(*cursor));
          } else {
            const std::optional<Update> u = feed.Next(*cursor, milliseconds(1000));
            if (!u) {  // stopping
              sink.done();
              return true;
            }
            text = EventsOf(*u);
            if (text.empty()) text = ": idle\n\n";  // a comment: keeps proxies and the socket alive
          }
          return sink.write(text.data(), text.size());
        });
  }

  // Commands only from this page: JSON (a cross-origin JSON POST needs a CORS preflight, which
  // this server never answers) and, when the browser names an Origin, the page's own.
  bool SameOrigin(const httplib::Request& req, httplib::Response& res) const {
    const std::string type = req.get_header_value("Content-Type");
    const std::string origin = req.get_header_value("Origin");
    const bool json = type.rfind("application/json", 0) == 0;
    const bool same = origin.empty() || origin == "http://" + req.get_header_value("Host");
    if (json && same) return true;
    res.status = 403;
    res.set_content(ErrorJson(protocol::ErrorCode::kBadRequest,
                              json ? "commands only from this page (Origin " + origin + ")"
                                   : "commands need Content-Type: application/json",
                              false),
                    "application/json");
    return false;
  }

  void Routes() {
    http.Get("/", [this](const httplib::Request&, httplib::Response& res) {
      ServeFile("index.html", res);
    });
    http.Get("/favicon.ico",
             [](const httplib::Request&, httplib::Response& res) { res.status = 204; });
    http.Get(R"(/static/([A-Za-z0-9_.-]+))",
             [this](const httplib::Request& req, httplib::Response& res) {
               ServeFile(req.matches[1], res);
             });
    http.set_mount_point("/lib/dygraphs", options.dygraphs_dir);
    http.Get("/api/stream",
             [this](const httplib::Request& req, httplib::Response& res) { Stream(req, res); });
    http.Get("/api/snapshot", [this](const httplib::Request& req, httplib::Response& res) {
      Cursor cursor = CursorOf(req);
      res.set_content(SnapshotJson(feed.Hello(cursor), Hello()), "application/json");
    });
    http.Post(R"(/api/([a-z]+))", [this](const httplib::Request& req, httplib::Response& res) {
      if (!SameOrigin(req, res)) return;
      const Answer a = RunCommand(client, req.matches[1], req.body);
      res.status = a.status;
      res.set_content(a.body, "application/json");
    });
  }
};

WebServer::WebServer(client::Client& client, FleetFeed& feed, WebOptions options)
    : impl_(std::make_unique<Impl>(client, feed, std::move(options))) {
  // One thread per open page (its stream) and per command in flight: 16 leave room for a few
  // pages and their commands (requests block up to the client's timeout).
  impl_->http.new_task_queue = [] { return new httplib::ThreadPool(16); };
  impl_->http.set_tcp_nodelay(true);  // a frame leaves at once, not after the peer's delayed ACK
  impl_->http.set_payload_max_length(1 << 20);
  impl_->Routes();
}

WebServer::~WebServer() = default;

int WebServer::Bind(const std::string& host, int port) {
  if (port == 0) return impl_->http.bind_to_any_port(host);
  return impl_->http.bind_to_port(host, port) ? port : -1;
}

void WebServer::Run() { impl_->http.listen_after_bind(); }

void WebServer::Stop() {
  impl_->feed.Close();
  impl_->http.stop();
}

}  // namespace sleigh::web
