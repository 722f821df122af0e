#include "fleet_feed.h"

#include <set>
#include <utility>

#include "web_json.h"

namespace sleigh::web {
namespace {

using std::chrono::milliseconds;
using SteadyClock = std::chrono::steady_clock;

// Every sample a stream holds now, without waiting.
template <class T, class F>
void Drain(client::Stream<T>& stream, F&& f) {
  while (auto v = stream.Next(milliseconds(0))) f(std::move(*v));
}

}  // namespace

FleetFeed::FleetFeed(client::Client& client, FeedOptions options)
    : client_(client),
      options_(options),
      states_(client.SubscribeState("", 1)),
      controllers_(client.SubscribeControllerStatus()),
      clocks_(client.SubscribeClock(1)),
      events_(client.SubscribeEvents()),
      start_(SteadyClock::now()),
      next_catalogue_(start_),
      decimator_(options.plots),
      thread_([this] { Run(); }) {}

FleetFeed::~FleetFeed() {
  Close();
  thread_.join();
}

void FleetFeed::Close() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closing_ = true;
  }
  cv_.notify_all();
}

uint64_t FleetFeed::frames() const {
  std::lock_guard<std::mutex> lock(mu_);
  return frame_seq_;
}

void FleetFeed::Run() {
  const auto period = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(1.0 / options_.display_hz));
  auto next = SteadyClock::now();
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      if (cv_.wait_until(lock, next, [this] { return closing_; })) return;
    }
    const auto now = SteadyClock::now();
    next = std::max(next + period, now);  // after a stall: one frame, not a burst
    if (now >= next_catalogue_) {
      ReadCatalogue();
      next_catalogue_ = now + std::chrono::duration_cast<SteadyClock::duration>(
                                  std::chrono::duration<double>(options_.catalogue_period));
    }
    ReadStreams();
    Publish(Seconds(now));
  }
}

void FleetFeed::ReadCatalogue() {
  std::vector<client::InstanceInfo> catalogue = client_.CatalogueNow();
  std::vector<client::ServerInfo> servers = client_.Servers(milliseconds(0));
  std::string catalogue_json = CatalogueJson(catalogue);
  std::set<std::string> alive;
  for (const auto& info : catalogue) alive.insert(info.id);
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& info : catalogue) decimator_.SetVelocityNames(info.id, info.velocity_names);
  decimator_.Retain(alive);
  if (catalogue_json != catalogue_) {
    catalogue_ = std::move(catalogue_json);
    ++catalogue_seq_;
  }
  servers_ = std::move(servers);
}

void FleetFeed::ReadStreams() {
  std::vector<protocol::State> states;
  std::vector<protocol::ControllerReport> reports;
  std::vector<protocol::Clock> clocks;
  std::vector<std::string> events;
  Drain(*states_, [&](protocol::State s) { states.push_back(std::move(s)); });
  Drain(*controllers_, [&](protocol::ControllerReport r) { reports.push_back(std::move(r)); });
  Drain(*clocks_, [&](protocol::Clock c) { clocks.push_back(std::move(c)); });
  Drain(*events_, [&](const protocol::Event& e) { events.push_back(EventJson(e)); });
  std::lock_guard<std::mutex> lock(mu_);
  for (auto& r : reports)
    decimator_.Offer(r);  // first: a state's plot sample takes the newest errors
  for (const auto& s : states) decimator_.Offer(s);
  for (auto& c : clocks) clock_by_server_[c.server] = std::move(c);
  for (auto& e : events) {
    events_kept_.push_back(std::move(e));
    ++events_seq_;
    if (events_kept_.size() > options_.events_kept) events_kept_.pop_front();
  }
}

void FleetFeed::Publish(double wall) {
  std::vector<protocol::State> states;
  std::vector<protocol::Clock> clocks;
  std::vector<protocol::ServerInfo> servers;
  {
    std::lock_guard<std::mutex> lock(mu_);
    states = decimator_.Frame();
    for (const auto& [name, c] : clock_by_server_) clocks.push_back(c);
    servers = servers_;
  }
  std::string body = FrameBodyJson(states, clocks, servers);
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (body == frame_body_) return;  // nothing moved (a paused world between two ServerInfos)
    frame_ = FrameJson(++frame_seq_, wall, body);
    frame_body_ = std::move(body);
  }
  cv_.notify_all();
}

Update FleetFeed::Collect(Cursor& cursor, bool whole) {
  Update u;
  if (whole || cursor.frame != frame_seq_) u.frame = frame_;
  cursor.frame = frame_seq_;
  if (whole || cursor.catalogue != catalogue_seq_)
    u.catalogue = catalogue_.empty() ? "[]" : catalogue_;
  cursor.catalogue = catalogue_seq_;
  if (whole || cursor.events != events_seq_) {
    const uint64_t first_kept = events_seq_ - events_kept_.size() + 1;
    std::vector<const std::string*> fresh;
    for (uint64_t n = std::max(cursor.events + 1, first_kept); n <= events_seq_; ++n)
      fresh.push_back(&events_kept_[n - first_kept]);
    u.events = JsonArray(fresh);
  }
  cursor.events = events_seq_;
  if (!cursor.focus.empty()) {
    std::vector<PlotSample> samples = decimator_.History(cursor.focus, cursor.focus_t);
    if (!samples.empty()) cursor.focus_t = samples.back().t;
    u.focus = FocusJson(cursor.focus, decimator_.Controller(cursor.focus), samples);
  }
  return u;
}

Update FleetFeed::Hello(Cursor& cursor) {
  std::lock_guard<std::mutex> lock(mu_);
  cursor.events = 0;
  return Collect(cursor, true);
}

std::optional<Update> FleetFeed::Next(Cursor& cursor, milliseconds timeout) {
  const auto deadline = SteadyClock::now() + timeout;
  std::unique_lock<std::mutex> lock(mu_);
  if (!cv_.wait_until(lock, deadline, [&] { return closing_ || frame_seq_ != cursor.frame; }))
    return Update{};
  if (closing_) return std::nullopt;
  if (cursor.pacer) {
    // Not due yet: wait for the pacer, then send the newest frame of that moment (a frame that
    // arrived early is never lost: a paused world may send no other).
    const double now = Seconds(SteadyClock::now());
    if (!cursor.pacer->Due(now)) {
      const auto due = start_ + std::chrono::duration_cast<SteadyClock::duration>(
                                    std::chrono::duration<double>(cursor.pacer->next()));
      if (cv_.wait_until(lock, due, [&] { return closing_; })) return std::nullopt;
      cursor.pacer->Due(Seconds(SteadyClock::now()));
    }
  }
  return Collect(cursor, false);
}

double FleetFeed::Seconds(std::chrono::steady_clock::time_point t) const {
  return std::chrono::duration<double>(t - start_).count();
}

}  // namespace sleigh::web
