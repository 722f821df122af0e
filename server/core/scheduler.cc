#include "sleigh/server/scheduler.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sleigh::server {

Scheduler::Scheduler(double rate_hz, double rtf, bool as_fast_as_possible, bool paused, double now)
    : rate_hz_(rate_hz),
      rtf_(rtf),
      afap_(as_fast_as_possible),
      paused_(paused),
      base_(now),
      load_since_(now) {
  lateness_.reserve(kWindow);
}

double Scheduler::NextTickAt() const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (paused_ || gate_ == protocol::TimeMode::kLockstep) return pending_steps_ > 0 ? -kInf : kInf;
  if (afap_ || gated()) return -kInf;
  return Deadline();
}

double Scheduler::BeginTick(double now) {
  tick_start_ = now;
  ++ticks_;
  if (pending_steps_ > 0) --pending_steps_;
  if (paused_ || afap_ || gated()) return dt();
  const double period = 1.0 / rate_hz_;
  double late = now - Deadline();
  if (late >= period) {
    const auto skipped = static_cast<uint64_t>(std::floor(late / period));
    missed_ += skipped;
    k_ += skipped;
    late = now - Deadline();
  }
  last_lateness_ = std::max(0.0, late);
  if (lateness_.size() < kWindow)
    lateness_.push_back(last_lateness_);
  else
    lateness_[lateness_next_] = last_lateness_;
  lateness_next_ = (lateness_next_ + 1) % kWindow;
  ++k_;
  return dt();
}

void Scheduler::EndTick(double now) { busy_ += now - tick_start_; }

void Scheduler::Pause() { paused_ = true; }

void Scheduler::Resume(double now) {
  // Pending steps stay: the next ticks take them (in lockstep, they are the only ticks), so
  // their step requests are answered.
  paused_ = false;
  base_ = now;
  k_ = 0;
}

void Scheduler::Start(double now) {
  base_ = now;
  k_ = 0;
  load_since_ = now;
  busy_ = 0.0;
}

void Scheduler::AddSteps(uint64_t ticks) { pending_steps_ += ticks; }

void Scheduler::SetRate(double rate_hz, double now) {
  rate_hz_ = rate_hz;
  base_ = now;
  k_ = 0;
}

void Scheduler::SetAsFastAsPossible(bool on, double now) {
  if (afap_ && !on) {
    base_ = now;
    k_ = 0;
  }
  afap_ = on;
}

void Scheduler::SetMode(protocol::TimeMode mode, double now) {
  using protocol::TimeMode;
  if (mode == TimeMode::kKeep) return;
  const bool was_gated = gated();
  if (mode == TimeMode::kLockstep || mode == TimeMode::kSynchronous) {
    gate_ = mode;
    afap_ = false;
    return;
  }
  gate_ = TimeMode::kRealtime;
  if (was_gated) {
    base_ = now;
    k_ = 0;
    afap_ = false;
  }
  SetAsFastAsPossible(mode == TimeMode::kAsFastAsPossible, now);
}

double Scheduler::LatenessPercentile(double p) const {
  if (lateness_.empty()) return 0.0;
  std::vector<double> v = lateness_;
  const size_t i =
      std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

double Scheduler::TakeLoad(double now) {
  const double span = now - load_since_;
  const double load = span > 0.0 ? busy_ / span : 0.0;
  busy_ = 0.0;
  load_since_ = now;
  return load;
}

}  // namespace sleigh::server
