#include "decimator.h"

#include <cmath>
#include <limits>

namespace sleigh::web {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

PlotColumns PlotColumnsOf(const std::vector<std::string>& velocity_names) {
  PlotColumns c;
  for (const char* name : {"omega", "omega1"}) {
    for (size_t i = 0; i < velocity_names.size() && !c.omega; ++i)
      if (velocity_names[i] == name) c.omega = i;
    if (c.omega) break;
  }
  return c;
}

Decimator::Decimator(Options options)
    : options_(options),
      capacity_(static_cast<size_t>(std::ceil(options.window / options.spacing)) + 1) {}

void Decimator::SetVelocityNames(const std::string& id, const std::vector<std::string>& names) {
  tracks_[id].columns = PlotColumnsOf(names);
}

PlotSample Decimator::Sample(const Track& track, const protocol::State& s) const {
  const PlotColumns c = track.columns.value_or(PlotColumns{0, 1});
  auto velocity = [&](std::optional<size_t> i) {
    return i && s.nq + *i < s.x.size() ? s.x[s.nq + *i] : kNaN;
  };
  PlotSample p;
  p.t = s.t;
  p.u = velocity(c.u);
  p.omega = velocity(c.omega);
  p.tau = s.tau;
  p.energy = s.energy;
  const control::ControllerStatus* status = track.controller ? &track.controller->status : nullptr;
  p.speed_error = status ? status->speed_error : kNaN;
  p.heading_error = status ? status->heading_error : kNaN;
  p.cross_track = status ? status->cross_track : kNaN;
  return p;
}

const PlotSample& Decimator::At(const Track& track, size_t i) {
  return track.ring[(track.head + i) % track.ring.size()];
}

void Decimator::Offer(const protocol::State& s) {
  Track& track = tracks_[s.id];
  track.latest = s;
  changed_ = true;
  if (!track.ring.empty()) {
    const double last = At(track, track.ring.size() - 1).t;
    if (s.t < last) {  // time went back (a replay looped): start again
      track.ring.clear();
      track.head = 0;
    } else if (s.t < last + options_.spacing * (1.0 - 1e-9)) {
      return;
    }
  }
  if (track.ring.size() < capacity_) {
    track.ring.push_back(Sample(track, s));
  } else {
    track.ring[track.head] = Sample(track, s);  // over the oldest
    track.head = (track.head + 1) % capacity_;
  }
}

void Decimator::Offer(const protocol::ControllerReport& r) { tracks_[r.id].controller = r; }

void Decimator::Retain(const std::set<std::string>& alive) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    if (alive.count(it->first))
      ++it;
    else
      it = tracks_.erase(it);
  }
}

std::vector<protocol::State> Decimator::Frame() {
  std::vector<protocol::State> out;
  out.reserve(tracks_.size());
  for (const auto& [id, track] : tracks_)
    if (track.latest) out.push_back(*track.latest);
  changed_ = false;
  return out;
}

std::optional<protocol::ControllerReport> Decimator::Controller(const std::string& id) const {
  const auto it = tracks_.find(id);
  return it == tracks_.end() ? std::nullopt : it->second.controller;
}

std::vector<PlotSample> Decimator::History(const std::string& id, double after) const {
  std::vector<PlotSample> out;
  const auto it = tracks_.find(id);
  if (it == tracks_.end() || it->second.ring.empty()) return out;
  const Track& track = it->second;
  const double newest = At(track, track.ring.size() - 1).t;
  for (size_t i = 0; i < track.ring.size(); ++i) {
    const PlotSample& p = At(track, i);
    if (p.t > after && p.t >= newest - options_.window) out.push_back(p);
  }
  return out;
}

bool FramePacer::Due(double now) {
  if (next_ && now < *next_) return false;
  // The next frame one period after this one's deadline, or after now when that has passed.
  next_ = next_ && now < *next_ + period_ ? *next_ + period_ : now + period_;
  return true;
}

}  // namespace sleigh::web
