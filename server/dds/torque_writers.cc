#include "sleigh/server/dds/torque_writers.h"

namespace sleigh::server::dds {

void TorqueWriters::Alive(Writer w, Participant p) {
  if (gone_.count(w) > 0) return;
  Entry& e = writers_[w];
  e.alive = true;
  if (p != 0) e.participant = p;
}

void TorqueWriters::Wrote(Writer w, Participant p, const std::string& id) {
  if (gone_.count(w) > 0) return;  // a late sample of a writer that went away
  Entry& e = writers_[w];          // not seen yet: its alive event may still be on its way
  if (e.participant == 0) e.participant = p;
  e.wrote.insert(id);
}

std::vector<std::string> TorqueWriters::NotAlive(Writer w) {
  std::set<std::string> lost;
  const auto it = writers_.find(w);
  if (it == writers_.end() || !it->second.alive) return {};  // unknown, or already reported
  Entry& e = it->second;
  e.alive = false;
  for (const std::string& id : e.wrote)
    if (!DrivenByAliveWriter(id)) lost.insert(id);
  e.wrote.clear();
  LoseRegistrations(e.participant, lost);
  return {lost.begin(), lost.end()};
}

std::vector<std::string> TorqueWriters::Gone(Writer w) {
  const std::vector<std::string> first = NotAlive(w);
  std::set<std::string> lost(first.begin(), first.end());
  if (gone_.insert(w).second) {
    gone_order_.push_back(w);
    if (gone_order_.size() > kGoneMemory) {
      gone_.erase(gone_order_.front());
      gone_order_.pop_front();
    }
  }
  const auto it = writers_.find(w);
  if (it == writers_.end()) return {lost.begin(), lost.end()};
  const Participant p = it->second.participant;
  writers_.erase(it);
  // A registration that came after this writer had lapsed (nothing was lost then) is lost when
  // the writer goes for good: its participant's lease ended, or it was deleted.
  LoseRegistrations(p, lost);
  return {lost.begin(), lost.end()};
}

void TorqueWriters::Registered(Participant p, const std::string& id) {
  if (p != 0) registered_[id] = p;
}

void TorqueWriters::Unregistered(Participant p, const std::string& id) {
  const auto it = registered_.find(id);
  if (it != registered_.end() && it->second == p) registered_.erase(it);
}

void TorqueWriters::LoseRegistrations(Participant p, std::set<std::string>& lost) {
  if (p != 0 && !HasBlankAliveWriter(p))
    for (const auto& [id, by] : registered_)
      if (by == p && !DrivenByAliveWriter(id)) lost.insert(id);
  for (const std::string& id : lost) registered_.erase(id);
}

bool TorqueWriters::DrivenByAliveWriter(const std::string& id) const {
  for (const auto& [w, e] : writers_)
    if (e.alive && e.wrote.count(id) > 0) return true;
  return false;
}

bool TorqueWriters::HasBlankAliveWriter(Participant p) const {
  for (const auto& [w, e] : writers_)
    if (e.alive && e.participant == p && e.wrote.empty()) return true;
  return false;
}

}  // namespace sleigh::server::dds
