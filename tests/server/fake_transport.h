// An in-process Transport for unit tests of the server core: keeps copies of everything the
// core publishes, in order.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sleigh/server/transport.h"

namespace sleigh::server::testing {

struct StateCopy {
  std::string id;
  uint64_t seq = 0;
  double t = 0.0;
  std::vector<double> x;
  double tau = 0.0, lambda = 0.0, energy = 0.0;
  ControlMode mode = ControlMode::kNone;
  InstanceStatus status = InstanceStatus::kRunning;
};

struct ReplyCopy {
  RequestOrigin origin;
  protocol::Reply data;
};

class FakeTransport : public Transport {
 public:
  void PublishState(const StateView& s) override {
    states.push_back({*s.id, s.seq, s.t, std::vector<double>(s.x, s.x + s.nq + s.nv), s.tau,
                      s.lambda, s.energy, s.mode, s.status});
  }
  void PublishInstance(const protocol::InstanceInfo& i) override {
    catalogue[i.id] = i;
    ++instance_publishes;
  }
  void RemoveInstance(const std::string& id) override {
    catalogue.erase(id);
    removed.push_back(id);
  }
  void WithdrawInstance(const std::string& id) override {
    catalogue.erase(id);
    withdrawn.push_back(id);
  }
  void PublishControllerStatus(const std::string& id, double,
                               const control::ControllerStatus&) override {
    controller_status.push_back(id);
  }
  void PublishClock(const protocol::Clock& c) override { clocks.push_back(c); }
  void PublishEvent(const protocol::Event& e) override { events.push_back(e); }
  void Publish(const protocol::Record& r) override {
    records.push_back(r);
    if (const auto* s = std::get_if<protocol::ServerInfo>(&r)) infos.push_back(*s);
  }
  void Reply(const RequestOrigin& o, const protocol::Reply& r) override {
    replies.push_back({o, r});
  }

  // States of one instance, in publishing order.
  std::vector<StateCopy> StatesOf(const std::string& id) const {
    std::vector<StateCopy> out;
    for (const auto& s : states)
      if (s.id == id) out.push_back(s);
    return out;
  }
  // Events of a kind.
  std::vector<protocol::Event> EventsOf(EventKind kind) const {
    std::vector<protocol::Event> out;
    for (const auto& e : events)
      if (e.kind == kind) out.push_back(e);
    return out;
  }

  std::vector<StateCopy> states;
  std::map<std::string, protocol::InstanceInfo> catalogue;  // the newest entry of each id
  size_t instance_publishes = 0;       // PublishInstance calls (catalogue changes)
  std::vector<std::string> removed;    // killed: disposed
  std::vector<std::string> withdrawn;  // given up to another server: not disposed
  std::vector<std::string> controller_status;
  std::vector<protocol::Clock> clocks;
  std::vector<protocol::Event> events;
  std::vector<protocol::Record> records;    // everything Publish got, in order
  std::vector<protocol::ServerInfo> infos;  // the ServerInfo records among them
  std::vector<ReplyCopy> replies;
};

}  // namespace sleigh::server::testing
