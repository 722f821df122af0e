#include "dds_transport.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <stdexcept>

#include "sleigh/wire/goal_wire.h"
#include "sleigh/wire/participant.h"
#include "sleigh/wire/topics.h"

namespace sleigh::server::dds {
namespace {

using wire::Endpoint;
using wire::Topic;

dds_entity_t MakeWriter(dds_entity_t participant, dds_entity_t publisher, Topic t,
                        const dds_topic_descriptor_t* desc) {
  auto topic_qos = wire::MakeQos(t, Endpoint::kTopic);
  const dds_entity_t topic = dds_create_topic(participant, desc, wire::TopicName(t), topic_qos.get(), nullptr);
  if (topic < 0)
    throw std::runtime_error(std::string("cannot create topic ") + wire::TopicName(t) + ": " + wire::DdsError(topic));
  auto qos = wire::MakeQos(t, Endpoint::kWriter);
  const dds_entity_t writer = dds_create_writer(publisher, topic, qos.get(), nullptr);
  if (writer < 0)
    throw std::runtime_error(std::string("cannot create writer for ") + wire::TopicName(t) + ": " +
                             wire::DdsError(writer));
  return writer;
}

// A key-only sample of a topic keyed by instance id.
template <class Sample>
Sample KeyOnly(const std::string& id) {
  Sample s{};
  wire::CopyBounded(s.id, id);
  return s;
}

}  // namespace

DdsTransport::DdsTransport(dds_entity_t participant, std::string server_name) : server_(std::move(server_name)) {
  dds_write_set_batch(true);
  publisher_ = dds_create_publisher(participant, nullptr, nullptr);
  if (publisher_ < 0) throw std::runtime_error("cannot create publisher: " + wire::DdsError(publisher_));
  state_ = MakeWriter(participant, publisher_, Topic::kState, &sleigh_State_desc);
  instances_ = MakeWriter(participant, publisher_, Topic::kInstances, &sleigh_InstanceInfo_desc);
  controller_ = MakeWriter(participant, publisher_, Topic::kController, &sleigh_ControllerStatus_desc);
  clock_ = MakeWriter(participant, publisher_, Topic::kClock, &sleigh_Clock_desc);
  events_ = MakeWriter(participant, publisher_, Topic::kEvents, &sleigh_Event_desc);
  servers_ = MakeWriter(participant, publisher_, Topic::kServers, &sleigh_ServerInfo_desc);
  reply_ = MakeWriter(participant, publisher_, Topic::kReply, &sleigh_Reply_desc);
  live_ = std::thread([this, participant] { AssertLiveliness(participant); });
}

DdsTransport::~DdsTransport() {
  {
    std::lock_guard<std::mutex> lock(live_mu_);
    live_stop_ = true;
  }
  live_wake_.notify_one();
  live_.join();
  dds_delete(publisher_);
}

void DdsTransport::AssertLiveliness(dds_entity_t participant) {
  const auto period = std::chrono::duration<double>(wire::kCatalogueAssertPeriod);
  std::unique_lock<std::mutex> lock(live_mu_);
  bool warned = false;
  while (!live_wake_.wait_for(lock, period, [this] { return live_stop_; })) {
    const dds_return_t rc = dds_assert_liveliness(participant);
    if (rc != DDS_RETCODE_OK && !warned) {
      spdlog::warn("cannot assert the participant's liveliness: {}; the catalogue may lapse", wire::DdsError(rc));
      warned = true;
    }
  }
}

void DdsTransport::Check(dds_return_t rc, const char* what) {
  if (rc == DDS_RETCODE_OK) return;
  // Never throw into the simulation thread: count, and log the first and every 1000th.
  if (write_failures_++ % 1000 == 0)
    spdlog::warn("dds write of {} failed: {} ({} failures so far)", what, wire::DdsError(rc), write_failures_);
}

void DdsTransport::PublishState(const StateView& state) {
  const sleigh_State s = ToWire(state);
  Check(dds_write(state_, &s), "state");
}

void DdsTransport::PublishInstance(const InstanceSnapshot& instance) {
  ToWire(instance, server_, &info_buffer_);
  Check(dds_write(instances_, &info_buffer_.info), "instance");
}

void DdsTransport::RemoveInstance(const std::string& id) {
  const auto info = KeyOnly<sleigh_InstanceInfo>(id);
  Check(dds_dispose(instances_, &info), "instance dispose");
  Check(dds_unregister_instance(instances_, &info), "instance unregister");
  const auto state = KeyOnly<sleigh_State>(id);
  Check(dds_dispose(state_, &state), "state dispose");
  Check(dds_unregister_instance(state_, &state), "state unregister");
  const auto status = KeyOnly<sleigh_ControllerStatus>(id);
  // The instance may never have had a controller status: nothing to dispose then.
  dds_instance_handle_t ih = dds_lookup_instance(controller_, &status);
  if (ih != DDS_HANDLE_NIL) {
    Check(dds_dispose_ih(controller_, ih), "controller dispose");
    Check(dds_unregister_instance_ih(controller_, ih), "controller unregister");
  }
}

void DdsTransport::WithdrawInstance(const std::string& id) {
  // Unregister only: the catalogue writer does not autodispose (topics.h), so the instance stays
  // alive for readers through the other server's writer. State and controller status dispose as
  // they always do; the other server's next tick brings the state back.
  const auto info = KeyOnly<sleigh_InstanceInfo>(id);
  Check(dds_unregister_instance(instances_, &info), "instance unregister");
  const auto state = KeyOnly<sleigh_State>(id);
  Check(dds_unregister_instance(state_, &state), "state unregister");
  const auto status = KeyOnly<sleigh_ControllerStatus>(id);
  dds_instance_handle_t ih = dds_lookup_instance(controller_, &status);
  if (ih != DDS_HANDLE_NIL) Check(dds_unregister_instance_ih(controller_, ih), "controller unregister");
}

void DdsTransport::PublishControllerStatus(const std::string& id, double t, const control::ControllerStatus& status) {
  ToWire(id, t, status, &status_buffer_);
  Check(dds_write(controller_, &status_buffer_.status), "controller status");
}

void DdsTransport::PublishClock(const ClockSample& clock) {
  const sleigh_Clock c = ToWire(clock, server_);
  Check(dds_write(clock_, &c), "clock");
}

void DdsTransport::PublishEvent(const EventRecord& event) {
  const sleigh_Event e = ToWire(event, server_);
  Check(dds_write(events_, &e), "event");
  const std::string who = event.id.empty() ? "" : "[" + event.id + "] ";
  const char* kind = protocol::ToString(event.kind);
  switch (event.severity) {
    case Severity::kInfo: spdlog::info("{}{}: {}", who, kind, event.text); break;
    case Severity::kWarning: spdlog::warn("{}{}: {}", who, kind, event.text); break;
    case Severity::kError: spdlog::error("{}{}: {}", who, kind, event.text); break;
  }
}

void DdsTransport::PublishServerInfo(const ServerSnapshot& info) {
  ToWire(info, &server_buffer_);
  Check(dds_write(servers_, &server_buffer_.info), "server info");
}

void DdsTransport::Reply(const RequestOrigin& origin, const ReplyData& reply) {
  ToWire(origin, reply, server_, &reply_buffer_);
  Check(dds_write(reply_, &reply_buffer_.reply), "reply");
  spdlog::debug("reply seq {} op {}: {} {}", origin.seq, origin.op, protocol::ToString(reply.result.code),
                reply.result.message);
}

void DdsTransport::Flush() {
  for (dds_entity_t w : {state_, clock_, controller_, instances_, events_, servers_, reply_}) dds_write_flush(w);
}

}  // namespace sleigh::server::dds
