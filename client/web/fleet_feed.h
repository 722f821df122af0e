// The DDS side of sleigh-web: one thread reads the client library's streams (states, controller
// reports, clocks, events; the catalogue and the servers from what the client already holds) at
// the display rate, keeps them in a Decimator, and publishes one frame per display period: the
// newest state of every instance, every server's clock and ServerInfo, as JSON. Browsers read
// it through Next() with a cursor of their own (an HTTP connection each, http_server.h).
//
// Never slows the server: the state, clock and controller topics are best-effort keep-last 1
// (the server's writes never wait for a reader), and the streams are read with depth 1, so
// between two frames DDS keeps only the newest sample of each instance and the rest are
// overwritten in the reader, not queued. A browser that reads slowly skips frames (each frame
// is whole); events and catalogue changes reach it in order through its own cursor.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "decimator.h"
#include "sleigh/client/client.h"

namespace sleigh::web {

struct FeedOptions {
  double display_hz = 20.0;       // frames per second of wall time
  double catalogue_period = 0.5;  // [s] between reads of the catalogue and the servers
  size_t events_kept = 200;       // the event log's length
  Decimator::Options plots;       // plot samples: spacing and window in simulated time
};

// What one browser has seen: the frame, catalogue version and event it got last, the instance
// it shows the plots of and the newest plot sample it got, and its own frame rate.
struct Cursor {
  uint64_t frame = 0;
  uint64_t catalogue = 0;
  uint64_t events = 0;  // events numbered from 1 as they arrived here
  std::string focus;    // empty: none
  double focus_t = -1e300;
  std::optional<FramePacer> pacer;  // empty: every frame
};

// What to send to one browser now; each part is JSON, empty when there is nothing new.
struct Update {
  std::string
      frame;  // {"seq":..,"wall":..,"sent":..,"states":[State..],"clocks":[Clock..],"servers":[ServerInfo..]}
  std::string catalogue;  // [InstanceInfo..]
  std::string events;     // [Event..], the ones after the cursor's
  std::string focus;      // {"id":..,"controller":ControllerReport|null,"samples":[PlotSample..]}
};

class FleetFeed {
 public:
  FleetFeed(client::Client& client, FeedOptions options);
  ~FleetFeed();  // stops the thread
  FleetFeed(const FleetFeed&) = delete;
  FleetFeed& operator=(const FleetFeed&) = delete;

  // Everything, for a browser that just connected: the newest frame, the catalogue, the events
  // kept, the whole plot history of cursor.focus.
  Update Hello(Cursor& cursor);
  // Waits up to `timeout` for a frame newer than the cursor's (and due for its pacer), then
  // returns what is new for it. nullopt when the feed is stopping; an empty Update on timeout.
  std::optional<Update> Next(Cursor& cursor, std::chrono::milliseconds timeout);
  // Wakes every Next() and makes them return nullopt (before the HTTP server stops).
  void Close();

  double display_hz() const { return options_.display_hz; }
  uint64_t frames() const;  // published so far

 private:
  void Run();
  void ReadStreams();
  void ReadCatalogue();
  void Publish(double wall);
  Update Collect(Cursor& cursor, bool whole);                     // mu_ held
  double Seconds(std::chrono::steady_clock::time_point t) const;  // since start_

  client::Client& client_;
  FeedOptions options_;
  std::unique_ptr<client::StateStream> states_;
  std::unique_ptr<client::ControllerStream> controllers_;
  std::unique_ptr<client::ClockStream> clocks_;
  std::unique_ptr<client::EventStream> events_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point next_catalogue_;

  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool closing_ = false;
  Decimator decimator_;                                     // mu_
  std::map<std::string, protocol::Clock> clock_by_server_;  // mu_
  std::vector<protocol::ServerInfo> servers_;               // mu_
  std::string frame_;                                       // mu_: the newest frame's JSON
  std::string frame_body_;               // mu_: the same without its number and time
  uint64_t frame_seq_ = 0;               // mu_
  std::string catalogue_;                // mu_: JSON
  uint64_t catalogue_seq_ = 0;           // mu_
  std::deque<std::string> events_kept_;  // mu_: JSON each, the newest last
  uint64_t events_seq_ = 0;              // mu_: number of the newest event

  std::thread thread_;  // last: starts after everything above exists
};

}  // namespace sleigh::web
