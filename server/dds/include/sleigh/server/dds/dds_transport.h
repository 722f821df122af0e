// The core's Transport on Cyclone DDS: one writer per published topic (QoS from
// sleigh::wire::MakeQos), samples translated by translate.h. Events are also logged.
//
// Write batching: the process's writers pack samples into as few datagrams as fit and send
// them on Flush (once per tick and after each batch of commands), instead of one datagram
// (one sendmsg) per sample. It makes the state of a large fleet cheap to publish; the DDS
// adapter turns it on for sleighd only (dds_write_set_batch is process-wide).
//
// Liveliness: the catalogue and ServerInfo writers are MANUAL_BY_PARTICIPANT (topics.h); a
// thread of the transport asserts the participant every wire::kCatalogueAssertPeriod, so the
// entries stay alive while the process lives, however busy or idle its simulation thread is.
//
// Registered states: Cyclone keeps a key's instance (ddsi_tkmap) only while something holds a
// reference to it, and a best-effort volatile writer holds none. So every state write created
// the instance, dropped it and queued its free on Cyclone's garbage-collector thread (about two
// allocations a write): 90 000 times a second at 1000 instances, piling up (1.8 MB at the peak,
// heaptrack) whenever that thread was starved, each new peak raising the resident set for good.
// PublishInstance therefore registers the id on the state writer once (`registered_` holds the
// live ids). Cyclone 0.10.2 never releases that reference (dds_unregister_instance's
// dds_instance_remove takes a reference and drops only its own), so an id's entry (about 150
// bytes) stays until the process ends and is reused if the id is spawned again; the catalogue
// writer's history already keeps every id's entry that way (its transient-local index takes a
// reference it never drops), so registering adds one such entry per distinct id, not a new kind
// of cost. Controller status ids share the catalogue's entries (Cyclone matches entries by
// serialized key, and the two appendable types serialize the id alike) and need no registration.
//
// Writer thread: the per-tick best-effort samples (states, controller status, clock) are copied
// into a batch on the simulation thread and written by the transport's own thread, so that the
// simulation thread steps the next tick while the last one's samples are serialized and sent
// (dds_write is about a third of a tick's work for a large fleet). Flush hands the batch over;
// at most one batch is in flight (Flush waits for the previous one). Every other call (catalogue,
// events, replies, server info, dispose) first waits until the writer thread has written all
// that came before it, so the order of everything a reader sees is what the core called.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_set>
#include <vector>

#include "sleigh/server/dds/name_check.h"
#include "sleigh/server/dds/translate.h"
#include "sleigh/server/log_limiter.h"
#include "sleigh/server/transport.h"
#include "sleigh/wire/topics.h"
#include "sleigh/wire/translate.h"

namespace sleigh::server::dds {

class DdsTransport final : public Transport {
 public:
  // Throws std::runtime_error when a topic or writer cannot be created.
  explicit DdsTransport(dds_entity_t participant);
  ~DdsTransport() override;
  DdsTransport(const DdsTransport&) = delete;
  DdsTransport& operator=(const DdsTransport&) = delete;

  void PublishState(const StateView& state) override;
  void PublishInstance(const protocol::InstanceInfo& instance) override;
  void RemoveInstance(const std::string& id) override;
  void WithdrawInstance(const std::string& id) override;
  void PublishControllerStatus(const std::string& id, double t,
                               const control::ControllerStatus& status) override;
  void PublishClock(const protocol::Clock& clock) override;
  void PublishEvent(const protocol::Event& event) override;
  void Publish(const protocol::Record& record) override;
  void Reply(const RequestOrigin& origin, const protocol::Reply& reply) override;
  void Flush() override;

  uint64_t write_failures() const { return write_failures_; }
  // From now on, every ServerInfo this server publishes first looks for another server of
  // `name` (name_check.h) and reports one with an error event (code DUPLICATE_ID).
  void WatchName(dds_entity_t participant, const std::string& name);
  // The state writer, for tests that look its instances up.
  dds_entity_t state_writer() const { return state_; }

 private:
  // One tick's best-effort samples; cleared without freeing, so a steady fleet allocates nothing.
  struct Batch {
    struct StateSample {
      sleigh_State state;
      double values[32];  // shape then velocity: the sample's sequences point here when written
    };
    std::vector<StateSample> states;
    size_t state_count = 0;
    std::vector<wire::WireBuffer<protocol::ControllerReport>> statuses;
    size_t status_count = 0;
    std::vector<sleigh_Clock> clocks;
    bool empty() const { return state_count == 0 && status_count == 0 && clocks.empty(); }
    void clear() { state_count = status_count = 0, clocks.clear(); }
  };

  void Check(dds_return_t rc, const char* what);
  void RegisterState(const std::string& id);  // once per id, see "Registered states"
  void AssertLiveliness(dds_entity_t participant);
  void Handover();  // simulation thread: gives the filled batch to the writer thread
  void Drain();     // simulation thread: Handover, then wait until it is written
  void WriterLoop();
  void Write(Batch& batch);

  dds_entity_t publisher_ = 0;
  dds_entity_t state_ = 0, instances_ = 0, controller_ = 0, clock_ = 0, events_ = 0, reply_ = 0;
  // Writes a record on its topic's writer (records_[TopicOf<T>::kTopic]).
  template <class T>
  void Write(const T& record);

  wire::WireBuffer<protocol::InstanceInfo> info_buffer_;
  wire::ReplyBuffer reply_buffer_;
  dds_entity_t records_[wire::kTopicCount] = {};  // writers of the protocol::Record types, by topic
  std::atomic<uint64_t> write_failures_{0};
  LogLimiter log_limiter_;
  std::unique_ptr<NameWatch> name_watch_;  // events are logged through it (the simulation thread's)

  std::unordered_set<std::string> registered_;  // ids registered on state_; simulation thread only
  Batch filling_;                               // simulation thread only
  Batch sending_;                               // the writer thread's while busy_
  std::mutex mu_;
  std::condition_variable work_, done_;
  bool busy_ = false;
  bool stop_ = false;
  std::mutex live_mu_;
  std::condition_variable live_wake_;
  bool live_stop_ = false;
  // Last: started when everything above exists.
  std::thread writer_;
  std::thread live_;
};

}  // namespace sleigh::server::dds
