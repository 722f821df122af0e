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
#pragma once

#include <dds/dds.h>

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "core/transport.h"
#include "translate.h"

namespace sleigh::server::dds {

class DdsTransport final : public Transport {
 public:
  // Throws std::runtime_error when a topic or writer cannot be created.
  DdsTransport(dds_entity_t participant, std::string server_name);
  ~DdsTransport() override;
  DdsTransport(const DdsTransport&) = delete;
  DdsTransport& operator=(const DdsTransport&) = delete;

  void PublishState(const StateView& state) override;
  void PublishInstance(const InstanceSnapshot& instance) override;
  void RemoveInstance(const std::string& id) override;
  void WithdrawInstance(const std::string& id) override;
  void PublishControllerStatus(const std::string& id, double t, const control::ControllerStatus& status) override;
  void PublishClock(const ClockSample& clock) override;
  void PublishEvent(const EventRecord& event) override;
  void PublishServerInfo(const ServerSnapshot& info) override;
  void Reply(const RequestOrigin& origin, const ReplyData& reply) override;
  void Flush() override;

  uint64_t write_failures() const { return write_failures_; }

 private:
  void Check(dds_return_t rc, const char* what);
  void AssertLiveliness(dds_entity_t participant);

  std::string server_;
  dds_entity_t publisher_ = 0;
  dds_entity_t state_ = 0, instances_ = 0, controller_ = 0, clock_ = 0, events_ = 0, servers_ = 0, reply_ = 0;
  InstanceInfoBuffer info_buffer_;
  ControllerStatusBuffer status_buffer_;
  ServerInfoBuffer server_buffer_;
  ReplyBuffer reply_buffer_;
  uint64_t write_failures_ = 0;
  std::mutex live_mu_;
  std::condition_variable live_wake_;
  bool live_stop_ = false;
  std::thread live_;  // last: started when everything else exists
};

}  // namespace sleigh::server::dds
