// When ticks happen, as pure arithmetic on wall times the caller passes in seconds (the loop
// uses a steady clock; tests pass numbers).
//
// Real time: tick k is due at base + k / rate_hz (absolute deadlines, so lateness does not
// accumulate). A tick that starts late by a whole period or more skips the deadlines it missed:
// they are counted as missed ticks and simulated time does NOT advance for them (each executed
// tick advances sim time by exactly dt = rtf / rate_hz, so a run is repeatable; the Clock topic
// shows the lag). Lateness = start - deadline of each executed real-time tick.
// As fast as possible: a tick is always due; nothing is late or missed.
// Paused: no tick is due, except the ticks requested by Step, which run back to back.
// Lockstep and synchronous (gated) modes: no wall deadlines. A lockstep tick is due when a step
// is pending; a synchronous tick whenever the world is not paused (or a step is pending). The
// loop runs a due gated tick only when the lockstep barrier (barrier.h) is complete.
// Start, Resume, a rate change and leaving as-fast-as-possible or a gated mode restart the
// deadline grid at `now`. Steps still pending on a resume or when a gated world goes back to
// real time are taken by the next ticks (so their requests are answered).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sleigh/protocol/codes.h"

namespace sleigh::server {

class Scheduler {
 public:
  Scheduler(double rate_hz, double rtf, bool as_fast_as_possible, bool paused, double now);

  // Wall time when the next tick is due; -inf: now; +inf: never (paused, no steps pending).
  double NextTickAt() const;
  // The tick that is due starts at `now`; returns its simulated dt [s].
  double BeginTick(double now);
  // It ended at `now` (for the load figure).
  void EndTick(double now);

  void Pause();
  void Resume(double now);
  // The deadline grid (and the load window) start at `now`: the owner calls this when it starts
  // ticking, so that the time between construction and the first tick is not counted as missed.
  void Start(double now);
  void AddSteps(uint64_t ticks);  // while paused
  void SetRate(double rate_hz, double now);
  void SetRtf(double rtf) { rtf_ = rtf; }
  void SetAsFastAsPossible(bool on, double now);
  // kRealtime, kAsFastAsPossible, kLockstep or kSynchronous (kKeep: no change).
  void SetMode(protocol::TimeMode mode, double now);

  double rate_hz() const { return rate_hz_; }
  double rtf() const { return rtf_; }
  double dt() const { return rtf_ / rate_hz_; }
  bool paused() const { return paused_; }
  bool as_fast_as_possible() const { return afap_; }
  bool gated() const { return gate_ != protocol::TimeMode::kRealtime; }
  protocol::TimeMode mode() const {
    return gated() ? gate_
           : afap_ ? protocol::TimeMode::kAsFastAsPossible
                   : protocol::TimeMode::kRealtime;
  }
  uint64_t pending_steps() const { return pending_steps_; }
  uint64_t ticks() const { return ticks_; }
  uint64_t missed_ticks() const { return missed_; }
  double last_lateness() const { return last_lateness_; }
  // Percentile p in [0, 1] of the lateness of the last kWindow real-time ticks [s].
  double LatenessPercentile(double p) const;
  // Busy fraction of the wall time since the last call (or since construction).
  double TakeLoad(double now);

  static constexpr size_t kWindow = 1000;  // ticks: 10 s at 100 Hz

 private:
  double Deadline() const { return base_ + static_cast<double>(k_) / rate_hz_; }

  double rate_hz_;
  double rtf_;
  bool afap_;
  protocol::TimeMode gate_ = protocol::TimeMode::kRealtime;  // kLockstep, kSynchronous: gated
  bool paused_;
  double base_;     // [s] wall time of grid index 0
  uint64_t k_ = 0;  // grid index of the next real-time tick
  uint64_t pending_steps_ = 0;
  uint64_t ticks_ = 0;
  uint64_t missed_ = 0;
  double last_lateness_ = 0.0;
  double tick_start_ = 0.0;
  double busy_ = 0.0;
  double load_since_;
  std::vector<double> lateness_;  // ring of the last kWindow values
  size_t lateness_next_ = 0;
};

}  // namespace sleigh::server
