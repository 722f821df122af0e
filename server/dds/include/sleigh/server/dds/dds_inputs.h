// sleighd's DDS inputs: one thread waits on the request (sleigh/request and sleigh/admin, split
// by role: wire::RequestTopic), torque and goal readers (a waitset
// with read conditions and a guard condition for shutdown), translates every sample into a core
// command and posts it to the simulation thread. It never touches the world itself.
//
// The catalogue (sleigh/instances) is read too: every entry of another server becomes a
// CatalogueEntry for the world (ids unique across servers), and so does an entry that stops
// being alive (killed, or its server's catalogue lease lapsed). It is taken before the requests
// at every wake-up, so a request that follows another server's spawn sees that spawn.
//
// Torque samples that are not data but an instance-state change (the writer's liveliness
// lapsed, or it was deleted: NOT_ALIVE_NO_WRITERS; or disposed) become TorqueWriterLost.
//
// Failures: a sample that cannot be translated or posted (an exception) is logged and turned
// into an INTERNAL error for the core (replied to, for a request; an event otherwise); the
// thread goes on and the loan is always returned. If the waitset itself fails the thread cannot
// go on: it calls `fatal` with the reason and ends (sleighd then stops and exits non-zero
// instead of serving deaf).
#pragma once

#include <dds/dds.h>

#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "sleigh/server/commands.h"
#include "sleigh/wire/topics.h"

namespace sleigh::server::dds {

class DdsInputs {
 public:
  using Post = std::function<void(Envelope)>;
  using Fatal = std::function<void(const std::string& reason)>;

  // Creates the readers; throws std::runtime_error on failure. Call Start to begin reading.
  // `fatal` is called on the input thread when it has to stop (see above).
  DdsInputs(dds_entity_t participant, std::string server_name, Post post, Fatal fatal = {});
  ~DdsInputs();  // Stop()
  DdsInputs(const DdsInputs&) = delete;
  DdsInputs& operator=(const DdsInputs&) = delete;

  void Start();
  void Stop();  // wakes the thread and joins it; idempotent

 private:
  void Run();
  void TakeCatalogue();
  void TakeRequests(dds_entity_t reader, wire::Topic topic);
  void TakeTorque();
  void TakeGoals();
  // Posts what `make` returns; an exception becomes an INTERNAL InvalidCommand for `origin`.
  template <class Make>
  void PostGuarded(const char* what, const std::optional<RequestOrigin>& origin, Make make);
  // Cyclone's listener thread: a torque writer's liveliness changed.
  static void OnLivelinessChanged(dds_entity_t reader, const dds_liveliness_changed_status_t status, void* self);
  void WriterNotAlive(dds_instance_handle_t writer);

  std::string server_;
  Post post_;
  Fatal fatal_;
  dds_entity_t subscriber_ = 0;
  dds_entity_t request_ = 0, admin_ = 0, torque_ = 0, goal_ = 0, catalogue_ = 0;
  dds_entity_t waitset_ = 0, guard_ = 0;
  std::thread thread_;
  // Which instances each torque writer (publication handle) has written: when its liveliness
  // lapses, those instances lose their torque writer. Filled by the input thread, read by the
  // listener thread.
  std::mutex writers_mu_;
  std::map<dds_instance_handle_t, std::set<std::string>> writer_ids_;
};

}  // namespace sleigh::server::dds
