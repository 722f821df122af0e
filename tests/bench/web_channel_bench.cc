// The streaming channel of sleigh-web, measured: server-sent events (cpp-httplib, what
// sleigh-web uses) against WebSocket (websocketpp, Debian's libwebsocketpp-dev) carrying the
// same frames to the same headless Chromium (run by tests/bench/run_web_channel.sh, not by
// ctest). No DDS: the frames are sleigh-web's own encoding (web_json.h) of N synthetic states,
// made at R Hz, so that only the channel differs.
//
// The page /channel.html?mode=sse|ws&seconds=T opens one channel, notes each frame's age on
// arrival (Date.now() minus the frame's "sent", stamped when it was made: the same clock, one
// machine), the JSON.parse time, frames and bytes received; it reads this process's CPU time
// (GET /cpu: getrusage) before and after. The driver (web_channel.mjs) prints one JSON line.
//
//   sleigh-web-channel-bench [--instances N] [--hz R]     prints "http://127.0.0.1:PORT/ ws PORT"
#include <sys/resource.h>

#define ASIO_STANDALONE
#include <httplib.h>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "web_json.h"

namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;

double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// N viscous-like states moving on circles, a little further each frame.
std::string MakeFrame(uint64_t seq, int n, double t) {
  std::vector<sleigh::protocol::State> states(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& s = states[static_cast<size_t>(i)];
    char id[16];
    std::snprintf(id, sizeof id, "v%04d", i);
    s.id = id;
    s.seq = seq * 5;
    s.t = t;
    const double a = 0.02 * t + i;
    s.x = {10 * std::cos(a) + i % 40, 10 * std::sin(a) + i / 40, a + 1.5708,
           0.2 + 0.1 * std::sin(3 * t), 0.02};
    s.tau = std::sin(t + i);
    s.lambda = 0.1 * std::cos(t);
    s.energy = 0.02 + 0.01 * std::sin(2 * t);
    s.mode = sleigh::protocol::ControlMode::kPeriodic;
  }
  sleigh::protocol::Clock c;
  c.server = "bench";
  c.sim_time = t;
  c.tick = seq * 5;
  c.rate_hz = 100;
  c.rtf = 1;
  return sleigh::web::FrameJson(seq, t, sleigh::web::FrameBodyJson(states, {c}, {}));
}

const char* kPage = R"(<!doctype html><meta charset="utf-8"><title>channel</title><body><script>
const q = new URLSearchParams(location.search);
const mode = q.get('mode'), seconds = Number(q.get('seconds') || 10);
const r = { mode, frames: 0, bytes: 0, ages: [], parse_ms: 0, cpu: null, first: 0, last: 0, done: false };
window.result = r;
const cpu = async () => (await (await fetch('/cpu')).json()).cpu;
function onData(text) {
  const arrived = Date.now();
  const p0 = performance.now();
  const f = JSON.parse(text);
  r.parse_ms += performance.now() - p0;
  r.ages.push(arrived - f.sent);
  if (!r.frames) r.first = arrived;
  r.last = arrived;
  r.frames++;
  r.bytes += text.length;
}
(async () => {
  const c0 = await cpu();
  let close;
  if (mode === 'sse') {
    const es = new EventSource('/sse');
    es.addEventListener('frame', (e) => onData(e.data));
    close = () => es.close();
  } else {
    const ws = new WebSocket(`ws://127.0.0.1:${q.get('wsport')}/`);
    ws.onmessage = (e) => onData(e.data);
    close = () => ws.close();
  }
  await new Promise((ok) => setTimeout(ok, seconds * 1000));
  close();
  r.cpu = (await cpu()) - c0;
  r.done = true;
})();
</script>)";

}  // namespace

int main(int argc, char** argv) {
  int n = 1000;
  double hz = 20.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--instances")
      n = std::atoi(argv[i + 1]);
    else if (a == "--hz")
      hz = std::atof(argv[i + 1]);
  }
  signal(SIGPIPE, SIG_IGN);

  // The newest frame, as sleigh-web's feed holds it.
  std::mutex mu;
  std::condition_variable cv;
  std::string frame;
  uint64_t seq = 0;
  std::atomic<bool> stop{false};

  WsServer ws;
  ws.clear_access_channels(websocketpp::log::alevel::all);
  ws.clear_error_channels(websocketpp::log::elevel::all);
  ws.init_asio();
  ws.set_reuse_addr(true);
  std::set<websocketpp::connection_hdl, std::owner_less<websocketpp::connection_hdl>> peers;
  ws.set_open_handler([&](websocketpp::connection_hdl h) {
    std::lock_guard<std::mutex> lock(mu);
    peers.insert(h);
  });
  ws.set_close_handler([&](websocketpp::connection_hdl h) {
    std::lock_guard<std::mutex> lock(mu);
    peers.erase(h);
  });
  ws.set_tcp_post_init_handler([&](websocketpp::connection_hdl h) {  // accepted: the socket is open
    asio::error_code ignored;
    ws.get_con_from_hdl(h)->get_raw_socket().set_option(asio::ip::tcp::no_delay(true),
                                                        ignored);  // as sleigh-web
  });
  ws.listen(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  ws.start_accept();
  asio::error_code ec;
  const int ws_port = ws.get_local_endpoint(ec).port();
  std::thread ws_thread([&] { ws.run(); });

  httplib::Server http;
  http.set_tcp_nodelay(true);
  http.Get("/channel.html", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(kPage, "text/html");
  });
  http.Get("/cpu", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("{\"cpu\":" + std::to_string(CpuSeconds()) + "}", "application/json");
  });
  http.Get("/sse", [&](const httplib::Request&, httplib::Response& res) {
    auto last = std::make_shared<uint64_t>(0);
    res.set_chunked_content_provider(
        "text/event-stream", [&, last](size_t, httplib::DataSink& sink) {
          std::unique_lock<std::mutex> lock(mu);
          cv.wait_for(lock, std::chrono::seconds(1), [&] { return stop || seq != *last; });
          if (stop) {
            sink.done();
            return true;
          }
          if (seq == *last) return sink.write(": idle\n\n", 8);
          *last = seq;
          const std::string text = "event: frame\ndata: " + frame + "\n\n";
          lock.unlock();
          return sink.write(text.data(), text.size());
        });
  });
  const int http_port = http.bind_to_any_port("127.0.0.1");
  std::thread http_thread([&] { http.listen_after_bind(); });

  std::thread producer([&] {
    const auto start = std::chrono::steady_clock::now();
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / hz));
    auto next = start;
    for (uint64_t k = 1; !stop; ++k) {
      next += period;
      std::this_thread::sleep_until(next);
      const double t =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::string f = MakeFrame(k, n, t);
      std::vector<websocketpp::connection_hdl> to;
      {
        std::lock_guard<std::mutex> lock(mu);
        frame = f;
        seq = k;
        to.assign(peers.begin(), peers.end());
      }
      cv.notify_all();
      for (const auto& h : to) ws.send(h, f, websocketpp::frame::opcode::text, ec);
    }
  });

  std::printf("http://127.0.0.1:%d/ ws %d\n", http_port, ws_port);
  std::fflush(stdout);
  // Runs until stdin closes (the driver's end).
  char buf[64];
  while (std::fgets(buf, sizeof buf, stdin) != nullptr) {
  }
  stop = true;
  cv.notify_all();
  producer.join();
  http.stop();
  http_thread.join();
  ws.stop_listening(ec);
  {
    std::lock_guard<std::mutex> lock(mu);
    for (const auto& h : peers) ws.close(h, websocketpp::close::status::going_away, "", ec);
  }
  ws.stop();
  ws_thread.join();
  return 0;
}
