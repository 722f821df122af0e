// What sleigh-web keeps of the fleet between the DDS streams (any rate) and the browser (the
// display rate): pure, no DDS, no clocks of its own (times are arguments), unit-tested.
//
//  - the newest state of each instance, handed out once per display frame (Frame): a server at
//    100 Hz with a 20 Hz display sends every fifth state of each instance; a paused world none;
//  - per instance, the last `window` seconds of simulated time of what the plots show (u, omega,
//    tau, energy and the controller's errors), one sample per `spacing` seconds of simulated
//    time (History): 60 s at 0.1 s is 600 samples, 64 B each, 38 kB per instance;
//  - FramePacer: at most one frame per period of wall time, without bursts after a stall.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sleigh/protocol/types.h"

namespace sleigh::web {

// Where u and omega are in State::x: u is the first reduced velocity x[nq] (the forward speed of
// the contact point; every model names it u); omega is the body's yaw rate: the velocity named
// "omega", else "omega1" (the first link of the two-link and shape-changing sleighs), else none
// (the model reports no yaw rate of its own: the plot stays empty).
struct PlotColumns {
  size_t u = 0;                 // offset into the velocities (0: x[nq])
  std::optional<size_t> omega;  // offset into the velocities
};
PlotColumns PlotColumnsOf(const std::vector<std::string>& velocity_names);

// One point of the plots of an instance. NaN: not known (no controller, no such velocity).
struct PlotSample {
  double t = 0.0;       // [s] simulated
  double u = 0.0;       // [m/s]
  double omega = 0.0;   // [rad/s]
  double tau = 0.0;     // [N m]
  double energy = 0.0;  // [J]
  // The controller's latest report at t (ControllerStatus: relative, rad, m).
  double speed_error = 0.0, heading_error = 0.0, cross_track = 0.0;

  template <class Self, class F>
  static void VisitFields(Self& s, F&& f) {
    f("t", s.t);
    f("u", s.u);
    f("omega", s.omega);
    f("tau", s.tau);
    f("energy", s.energy);
    f("speed_error", s.speed_error);
    f("heading_error", s.heading_error);
    f("cross_track", s.cross_track);
  }
};

class Decimator {
 public:
  struct Options {
    double spacing = 0.1;  // [s] simulated, between plot samples
    double window = 60.0;  // [s] simulated, of plot samples kept
  };
  explicit Decimator(Options options);
  Decimator() : Decimator(Options{}) {}

  // The velocity names of an instance (its catalogue entry), for PlotColumnsOf. Until they are
  // known, omega is taken as the second velocity.
  void SetVelocityNames(const std::string& id, const std::vector<std::string>& names);
  void Offer(const protocol::State& s);
  void Offer(const protocol::ControllerReport& r);
  // Forgets every instance not in `alive` (killed: its last state would stay on the map).
  void Retain(const std::set<std::string>& alive);

  // True when a state arrived since the last Frame().
  bool changed() const { return changed_; }
  // The newest state of every instance, in id order; clears changed().
  std::vector<protocol::State> Frame();
  // The newest controller report of `id`, if it has one.
  std::optional<protocol::ControllerReport> Controller(const std::string& id) const;
  // The plot samples of `id` with t > after, oldest first.
  std::vector<PlotSample> History(const std::string& id, double after = -1e300) const;

 private:
  struct Track {
    std::optional<protocol::State> latest;
    std::optional<protocol::ControllerReport> controller;
    std::optional<PlotColumns> columns;  // from the catalogue
    std::vector<PlotSample> ring;        // up to capacity_; once full, the oldest at `head`
    size_t head = 0;
  };
  PlotSample Sample(const Track& track, const protocol::State& s) const;
  static const PlotSample& At(const Track& track, size_t i);  // i-th oldest

  Options options_;
  size_t capacity_;  // window / spacing, rounded up
  std::map<std::string, Track> tracks_;
  bool changed_ = false;
};

// At most one frame per `period` seconds: Due(now) is true at most once per period, and after a
// stall of several periods it is true once, not once per missed period.
class FramePacer {
 public:
  explicit FramePacer(double period) : period_(period) {}
  bool Due(double now);
  // When the next frame is due (-inf before the first).
  double next() const { return next_.value_or(-1e300); }

 private:
  double period_;
  std::optional<double> next_;
};

}  // namespace sleigh::web
