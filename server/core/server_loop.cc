#include "sleigh/server/server_loop.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sleigh/models/limits.h"
#include "sleigh/protocol/overloaded.h"
#include "sleigh/protocol/version.h"

namespace sleigh::server {
namespace {

constexpr double kServerInfoPeriod = 1.0;  // [s] wall
constexpr double kNever = std::numeric_limits<double>::infinity();
// Every catalogue entry is written again this often [s wall]: a reader that saw this server's
// liveliness lapse for a moment (its own process starved past the lease, a lost liveliness
// message) holds the entries as not alive until they are written again; this bounds that.
constexpr double kCatalogueRefreshPeriod = 5.0;
constexpr uint64_t kMaxStep = 1000000;  // ticks in one step request
// [s] wall: how long a gated tick waits for its controllers before the unanswered states are
// published again (a lost best-effort sample must not stall the barrier until its timeout).
constexpr double kRepublishPeriod = 0.1;

}  // namespace

ServerLoop::ServerLoop(const ServerConfig& config, Transport& transport)
    : start_(std::chrono::steady_clock::now()),
      world_(config, transport),
      scheduler_(config.rate_hz, config.rtf, config.as_fast_as_possible, config.start_paused, 0.0),
      planner_([this](PlanOutcome outcome) {
        Post({PlanDone{std::make_shared<PlanOutcome>(std::move(outcome))}, std::nullopt});
      }) {
  world_.SetPlanner(&planner_);
  // The one place the core's wall clock meets UTC: catalogue entries carry their spawn time.
  world_.SetUtcAtZero(
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count() -
      Now());
  // Lockstep modes from the config (realtime keeps config.as_fast_as_possible as constructed).
  if (config.time_mode == TimeMode::kLockstep || config.time_mode == TimeMode::kSynchronous)
    scheduler_.SetMode(config.time_mode, 0.0);
}

double ServerLoop::Now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ServerLoop::SetCheckpointSink(double period, std::function<void(FleetCheckpoint)> sink) {
  checkpoint_period_ = period;
  checkpoint_sink_ = std::move(sink);
}

FleetCheckpoint ServerLoop::Capture() const {
  FleetCheckpoint c = world_.Capture();
  c.rate_hz = scheduler_.rate_hz();
  c.rtf = scheduler_.rtf();
  c.time_mode = scheduler_.mode();
  c.paused = scheduler_.paused();
  return c;
}

void ServerLoop::Post(Envelope envelope) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    queue_.push_back(std::move(envelope));
  }
  wake_.notify_one();
}

void ServerLoop::Stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_one();
}

double ServerLoop::TickDueAt() const {
  const double due = scheduler_.NextTickAt();
  if (!scheduler_.gated() || due == kNever) return due;
  return GatedTickReady() ? due : kNever;
}

bool ServerLoop::GatedTickReady() const {
  // Synchronous with nobody registered: nothing to wait for, and nothing to drive the clock
  // either; only step requests tick (as in lockstep).
  const bool released = scheduler_.pending_steps() > 0 || !world_.barrier().empty();
  return released && world_.BarrierComplete() && world_.plans_pending() == 0;
}

void ServerLoop::Run() {
  // Deadlines count from now, not from construction: spawning the fleet and starting DDS in
  // between are not missed ticks.
  scheduler_.Start(Now());
  world_.Emit(Severity::kInfo, EventKind::kServerStarted, ErrorCode::kOk, "",
              world_.config().name + " started with " + std::to_string(world_.fleet().size()) +
                  " instances",
              Now());
  double next_info = 0.0;
  double next_republish = Now() + kRepublishPeriod;
  double next_refresh = kCatalogueRefreshPeriod;
  // The first checkpoint at once: the fleet as it starts (spawned or restored) is on disk.
  double next_checkpoint = checkpoint_sink_ ? Now() : kNever;
  std::deque<Envelope> batch;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      for (;;) {
        if (stop_ || !queue_.empty()) break;
        const double waiting =
            scheduler_.gated() && !world_.BarrierComplete() ? next_republish : kNever;
        const double due =
            std::min({TickDueAt(), next_info, waiting, next_refresh, next_checkpoint});
        const double now = Now();
        if (due <= now) break;
        wake_.wait_until(lock,
                         start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(due)));
      }
      if (stop_) break;
      batch.swap(queue_);
    }
    for (const Envelope& e : batch) Dispatch(e, Now());
    if (!batch.empty()) world_.transport().Flush();
    batch.clear();

    const double now = Now();
    if (TickDueAt() <= now) {
      // Command timeouts (wall seconds) do not run in lockstep: a tick may wait any time for its
      // controllers or a step, and wall time must not enter a lockstep run. There the fail-safes
      // are the torque writers' liveliness and the barrier's lockstep_timeout; the watchdogs
      // count again from the switch back to real time.
      if (scheduler_.gated()) world_.RestartWatchdogs(now);
      const double dt = scheduler_.BeginTick(now);
      world_.Tick(dt, now);
      scheduler_.EndTick(Now());
      PublishClock(now);
      next_republish = now + kRepublishPeriod;
      // Step requests are answered when their last tick has run.
      auto done = [&](const auto& s) { return s.first <= world_.tick(); };
      for (const auto& s : step_replies_)
        if (done(s)) world_.Reply(s.second, protocol::Reply{});
      step_replies_.erase(std::remove_if(step_replies_.begin(), step_replies_.end(), done),
                          step_replies_.end());
      world_.transport().Flush();
    } else if (scheduler_.gated() && !world_.BarrierComplete() && now >= next_republish) {
      world_.LockstepWait(now, world_.config().lockstep_timeout);
      world_.transport().Flush();
      next_republish = now + kRepublishPeriod;
    }
    if (now >= next_info) {
      PublishServerInfo(now);
      world_.transport().Flush();
      next_info = now + kServerInfoPeriod;
    }
    if (now >= next_refresh) {
      world_.RepublishCatalogue();
      world_.transport().Flush();
      next_refresh = now + kCatalogueRefreshPeriod;
    }
    if (now >= next_checkpoint) {
      checkpoint_sink_(Capture());
      next_checkpoint = now + checkpoint_period_;
    }
  }
  if (checkpoint_sink_) checkpoint_sink_(Capture());
  world_.Emit(Severity::kInfo, EventKind::kServerStopping, ErrorCode::kOk, "",
              world_.config().name + " stopping", Now());
  world_.transport().Flush();
}

void ServerLoop::Dispatch(const Envelope& envelope, double now) {
  if (envelope.origin && !envelope.origin->key.empty() && !world_.AdmitKeyed(*envelope.origin, now))
    return;
  // clang-format off
  const protocol::Overloaded dispatch{
      [&](const FleetCommand& c) { world_.Handle(c, envelope.origin, now); },
      [&](const WorldControl& c) { Control(c, envelope.origin, now); },
      [&](const Notice& n) { world_.Handle(n, envelope.origin, now); },
  };
  // clang-format on
  std::visit(dispatch, envelope.command);
}

void ServerLoop::Control(const WorldControl& control, const std::optional<RequestOrigin>& origin,
                         double now) {
  // What changed, for the event; nothing when the command was rejected or replies later.
  const std::optional<std::string> what =
      std::visit(protocol::Overloaded{
                     [&](const PauseCommand&) -> std::optional<std::string> {
                       scheduler_.Pause();
                       return "paused";
                     },
                     [&](const ResumeCommand&) -> std::optional<std::string> {
                       if (scheduler_.paused()) world_.RestartWatchdogs(now);
                       scheduler_.Resume(now);
                       return "resumed";
                     },
                     [&](const StepCommand& c) { return Step(c, origin, now); },
                     [&](const SetRateCommand& c) { return SetRate(c, origin, now); },
                 },
                 control);
  if (!what) return;
  world_.Emit(Severity::kInfo, EventKind::kWorldChanged, ErrorCode::kOk, "", *what, now);
  PublishClock(now);
  PublishServerInfo(now);
  if (origin) world_.Reply(*origin, protocol::Reply{});
}

std::optional<std::string> ServerLoop::Step(const StepCommand& c,
                                            const std::optional<RequestOrigin>& origin,
                                            double now) {
  if (!scheduler_.paused() && !scheduler_.gated()) {
    world_.Reject(origin, "",
                  {ErrorCode::kBadRequest,
                   "step: the world is running in real time; pause first (or use lockstep)"},
                  now);
    return std::nullopt;
  }
  if (c.ticks < 1 || c.ticks > kMaxStep) {
    world_.Reject(origin, "",
                  {ErrorCode::kBadRequest, "step: ticks must be in 1.." + std::to_string(kMaxStep)},
                  now);
    return std::nullopt;
  }
  // Paused time does not count for the command watchdogs: the world starts moving again now
  // (steps already pending: it is moving, and the watchdogs count on).
  if (scheduler_.pending_steps() == 0) world_.RestartWatchdogs(now);
  const uint64_t target = world_.tick() + scheduler_.pending_steps() + c.ticks;
  scheduler_.AddSteps(c.ticks);
  if (origin) step_replies_.emplace_back(target, *origin);
  world_.Emit(Severity::kInfo, EventKind::kWorldChanged, ErrorCode::kOk, "",
              "step " + std::to_string(c.ticks) + " ticks", now);
  return std::nullopt;  // replied when the ticks have run
}

std::optional<std::string> ServerLoop::SetRate(const SetRateCommand& c,
                                               const std::optional<RequestOrigin>& origin,
                                               double now) {
  // 0 keeps the current value (the wire's kKeep); the pair that results must be steppable.
  const double rate_hz = c.rate_hz == 0.0 ? scheduler_.rate_hz() : c.rate_hz;
  const double rtf = c.rtf == 0.0 ? scheduler_.rtf() : c.rtf;
  const std::string error = models::RateError(rate_hz, rtf);
  if (!error.empty()) {
    world_.Reject(origin, "", {ErrorCode::kInvalidParameter, error}, now);
    return std::nullopt;
  }
  if (c.rate_hz > 0.0) scheduler_.SetRate(c.rate_hz, now);
  if (c.rtf > 0.0) scheduler_.SetRtf(c.rtf);
  if (c.mode != TimeMode::kKeep) {
    if (scheduler_.gated()) world_.RestartWatchdogs(now);
    scheduler_.SetMode(c.mode, now);
  }
  return "rate " + models::FormatValue(scheduler_.rate_hz()) + " Hz, rtf " +
         models::FormatValue(scheduler_.rtf()) + ", " + protocol::ToString(scheduler_.mode());
}

void ServerLoop::PublishClock(double now) {
  protocol::Clock c;
  c.server = world_.config().name;
  c.tick = world_.tick();
  c.sim_time = world_.sim_time();
  c.wall_time = now;
  c.rate_hz = scheduler_.rate_hz();
  c.rtf = scheduler_.rtf();
  c.paused = scheduler_.paused();
  c.as_fast_as_possible = scheduler_.as_fast_as_possible();
  c.missed_ticks = scheduler_.missed_ticks();
  c.lateness = scheduler_.last_lateness();
  world_.transport().PublishClock(c);
}

void ServerLoop::PublishServerInfo(double now) {
  protocol::ServerInfo s;
  s.name = world_.config().name;
  s.version = protocol::kVersion;
  s.instances = static_cast<uint32_t>(world_.fleet().size());
  s.capacity = static_cast<uint32_t>(world_.config().capacity);
  s.rate_hz = scheduler_.rate_hz();
  s.rtf = scheduler_.rtf();
  s.paused = scheduler_.paused();
  s.as_fast_as_possible = scheduler_.as_fast_as_possible();
  s.ticks = scheduler_.ticks();
  s.missed_ticks = scheduler_.missed_ticks();
  s.lateness_p50 = scheduler_.LatenessPercentile(0.5);
  s.lateness_p99 = scheduler_.LatenessPercentile(0.99);
  s.load = scheduler_.TakeLoad(now);
  for (const auto& info : models::Catalogue()) s.models.push_back(info.id);
  s.time_mode = scheduler_.mode();
  s.controllers = static_cast<uint32_t>(world_.barrier().size());
  world_.transport().Publish(s);
}

}  // namespace sleigh::server
