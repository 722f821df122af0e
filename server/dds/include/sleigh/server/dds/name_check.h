// Server names are unique on a domain (they route requests and own catalogue entries): two
// `sleighd --name twin` used to both run, every command ran twice and every spawn timed out.
//
// LiveServerNamed: before a server publishes anything, it listens to sleigh/servers for
// `window` seconds. Every live server writes its ServerInfo every second, so a live server of
// that name writes one within a window longer than a second; a dead one's last sample (kept
// transient-local, alive until its 2 s writer lease lapses) was written before the window began
// and does not count (a server restarted at once under its name after a kill -9 starts).
// sleighd exits 2 when it returns true.
//
// NameWatch: after the start, a collision (two servers that started in the same window) is seen
// as a ServerInfo of this name from a writer other than this server's own; Poll returns its
// count since the last call, for an error event.
#pragma once

#include <dds/dds.h>

#include <string>

namespace sleigh::server::dds {

bool LiveServerNamed(dds_entity_t participant, const std::string& name, double window);

class NameWatch {
 public:
  // `own_writer`: this server's ServerInfo writer (its samples are not a collision).
  NameWatch(dds_entity_t participant, std::string name, dds_instance_handle_t own_writer);
  ~NameWatch();
  NameWatch(const NameWatch&) = delete;
  NameWatch& operator=(const NameWatch&) = delete;
  // ServerInfo samples of this name from other writers taken since the last call.
  int Poll();

 private:
  std::string name_;
  dds_instance_handle_t own_writer_;
  dds_entity_t reader_ = 0;
};

}  // namespace sleigh::server::dds
