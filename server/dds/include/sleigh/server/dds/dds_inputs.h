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
// A torque writer's loss becomes TorqueWriterLost, two ways: a torque sample that is not data
// but an instance-state change (the writer's liveliness lapsed, or it was deleted:
// NOT_ALIVE_NO_WRITERS; or disposed), and the torque reader's liveliness-changed status, which
// names the writer: its listener queues each change for the input thread (woken by a second
// guard condition), and TorqueWriters (torque_writers.h) decides which instances lost their
// last writer, from the samples taken and the lockstep registrations seen in the requests.
//
// Cyclone DDS 0.10.2 facts this rests on (the first two [verified] with two plain Cyclone
// processes on loopback, a MANUAL_BY_TOPIC writer with a 0.5 s lease and a reader; the others
// read in the 0.10.2 source: dds_reader.c, ddsi_endpoint.c, q_lease.c, q_receive.c):
// * The reader ties a writer to an instance only through the writer's samples. A writer that
//   never writes lapses one lease after the reader discovered it (liveliness-changed alive -1 /
//   not_alive +1 with its publication handle), and no instance changes state: it registered
//   none, so no NOT_ALIVE sample comes. Its participant's lease (10 s) then removes it
//   (not_alive -1). This is how a controller killed between its registration and its first
//   answer looked to the server, which before this tracked writers by their samples only: the
//   lapse named an unknown writer and was dropped, and the barrier waited for the dead
//   controller until lockstep_timeout (30 s in the test).
// * After a lapse, dds_assert_liveliness alone does not make the writer alive again on the
//   reader side (20 asserts over 2 s did nothing); its next write does (not_alive -1 /
//   alive +1). The proxy writer's lease is renewed by an assert only while it has not expired.
// * The listener is called once per change, serialized, with the change fields of that change
//   only (reset on invoke): ADD_ALIVE alive +1, ALIVE_TO_NOT_ALIVE alive -1 / not_alive +1,
//   NOT_ALIVE_TO_ALIVE the opposite, REMOVE_ALIVE alive -1, REMOVE_NOT_ALIVE not_alive -1. A
//   "twitch" (lapsed and alive again before the reader was told) comes as two calls, a lapse and
//   alive again, while the instances do not change state: here it is a loss like any lapse.
//   It runs on Cyclone's threads (the lease check, the receive thread).
// * A MANUAL_BY_TOPIC lease starts at discovery, so a writer created long before its first
//   write (a registration request in between, on a loaded machine) can lapse before it wrote.
//
// Failures: a sample that cannot be translated or posted (an exception) is logged and turned
// into an INTERNAL error for the core (replied to, for a request; an event otherwise); the
// thread goes on and the loan is always returned. If the waitset itself fails the thread cannot
// go on: it calls `fatal` with the reason and ends (sleighd then stops and exits non-zero
// instead of serving deaf).
#pragma once

#include <dds/dds.h>

#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "sleigh/server/commands.h"
#include "sleigh/server/dds/torque_writers.h"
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
  // Cyclone's listener thread: a torque writer's liveliness changed; queued for the input thread.
  static void OnLivelinessChanged(dds_entity_t reader, const dds_liveliness_changed_status_t status,
                                  void* self);
  // The input thread: the queued liveliness changes, through writers_; posts the losses.
  void TakeWriterChanges();
  // A (un)registration request tells writers_ which participant registered which controller.
  void NoteRegistration(const Envelope& envelope, dds_instance_handle_t request_writer);
  // The participant instance handle of a writer matched by `reader`; 0 if it is not matched.
  static TorqueWriters::Participant ParticipantOf(dds_entity_t reader,
                                                  dds_instance_handle_t writer);
  void PostLost(const std::vector<std::string>& ids, const char* why);

  std::string server_;
  Post post_;
  Fatal fatal_;
  dds_entity_t subscriber_ = 0;
  dds_entity_t request_ = 0, admin_ = 0, torque_ = 0, goal_ = 0, catalogue_ = 0;
  dds_entity_t waitset_ = 0, guard_ = 0;
  dds_entity_t writer_change_ = 0;  // guard condition: a liveliness change was queued
  std::thread thread_;
  enum class Liveliness { kAlive, kNotAlive, kGone };
  std::mutex changes_mu_;  // the listener's queue; everything else is the input thread's
  std::vector<std::pair<Liveliness, dds_instance_handle_t>> changes_;
  TorqueWriters writers_;
};

}  // namespace sleigh::server::dds
