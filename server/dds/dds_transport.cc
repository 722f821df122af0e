#include "sleigh/server/dds/dds_transport.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <tuple>
#include <unordered_set>
#include <variant>

#include "sleigh/wire/participant.h"
#include "sleigh/wire/topics.h"

namespace sleigh::server::dds {
namespace {

using wire::Endpoint;
using wire::Topic;

dds_entity_t MakeWriter(dds_entity_t participant, dds_entity_t publisher, Topic t,
                        const dds_topic_descriptor_t* desc) {
  const dds_entity_t topic = wire::MakeTopic(participant, t, desc);
  auto qos = wire::MakeQos(t, Endpoint::kWriter);
  const dds_entity_t writer = dds_create_writer(publisher, topic, qos.get(), nullptr);
  if (writer < 0)
    throw std::runtime_error(std::string("cannot create writer for ") + wire::TopicName(t) + ": " +
                             wire::DdsError(writer));
  return writer;
}

// The alternatives of protocol::Record as a tuple of default values (their types are what counts).
template <class V>
struct TupleOf;
template <class... T>
struct TupleOf<std::variant<T...>> {
  using type = std::tuple<T...>;
};
using RecordTypes = TupleOf<protocol::Record>::type;

// A key-only sample of a topic keyed by instance id.
template <class Sample>
Sample KeyOnly(const std::string& id) {
  Sample s{};
  wire::CopyBounded(s.id, id);
  return s;
}

}  // namespace

DdsTransport::DdsTransport(dds_entity_t participant) {
  dds_write_set_batch(true);
  publisher_ = dds_create_publisher(participant, nullptr, nullptr);
  if (publisher_ < 0)
    throw std::runtime_error("cannot create publisher: " + wire::DdsError(publisher_));
  state_ = MakeWriter(participant, publisher_, Topic::kState, &sleigh_State_desc);
  instances_ = MakeWriter(participant, publisher_, Topic::kInstances, &sleigh_InstanceInfo_desc);
  controller_ =
      MakeWriter(participant, publisher_, Topic::kController, &sleigh_ControllerStatus_desc);
  clock_ = MakeWriter(participant, publisher_, Topic::kClock, &sleigh_Clock_desc);
  events_ = MakeWriter(participant, publisher_, Topic::kEvents, &sleigh_Event_desc);
  // One writer per Record type, made from the type's topic.
  std::apply(
      [&](auto... tag) {
        ((records_[static_cast<int>(wire::TopicOf<decltype(tag)>::kTopic)] =
              MakeWriter(participant, publisher_, wire::TopicOf<decltype(tag)>::kTopic,
                         wire::TopicOf<decltype(tag)>::Descriptor())),
         ...);
      },
      RecordTypes{});
  reply_ = MakeWriter(participant, publisher_, Topic::kReply, &sleigh_Reply_desc);
  live_ = std::thread([this, participant] { AssertLiveliness(participant); });
  writer_ = std::thread([this] { WriterLoop(); });
}

DdsTransport::~DdsTransport() {
  Drain();
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  work_.notify_one();
  writer_.join();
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
      spdlog::warn("cannot assert the participant's liveliness: {}; the catalogue may lapse",
                   wire::DdsError(rc));
      warned = true;
    }
  }
}

void DdsTransport::Check(dds_return_t rc, const char* what) {
  if (rc == DDS_RETCODE_OK) return;
  // Never throw into the simulation (or writer) thread: count, and log the first and every 1000th.
  const uint64_t n = write_failures_++;
  if (n % 1000 == 0)
    spdlog::warn("dds write of {} failed: {} ({} failures so far)", what, wire::DdsError(rc),
                 n + 1);
}

void DdsTransport::Handover() {
  if (filling_.empty()) return;
  std::unique_lock<std::mutex> lock(mu_);
  done_.wait(lock, [this] { return !busy_; });
  std::swap(filling_, sending_);
  busy_ = true;
  lock.unlock();
  work_.notify_one();
  filling_.clear();
}

void DdsTransport::Drain() {
  Handover();
  std::unique_lock<std::mutex> lock(mu_);
  done_.wait(lock, [this] { return !busy_; });
}

void DdsTransport::WriterLoop() {
  for (;;) {
    std::unique_lock<std::mutex> lock(mu_);
    work_.wait(lock, [this] { return busy_ || stop_; });
    if (!busy_) return;  // stop_, nothing left to write
    lock.unlock();
    Write(sending_);
    lock.lock();
    busy_ = false;
    lock.unlock();
    done_.notify_all();
  }
}

void DdsTransport::Write(Batch& batch) {
  // States first, the clock last: a reader that sees tick k's clock has been sent its states.
  for (size_t i = 0; i < batch.state_count; ++i) {
    Batch::StateSample& b = batch.states[i];
    b.state.shape._buffer = b.values;
    b.state.velocity._buffer = b.values + 16;
    Check(dds_write(state_, &b.state), "state");
  }
  for (size_t i = 0; i < batch.status_count; ++i) {
    wire::WireBuffer<protocol::ControllerReport>& b = batch.statuses[i];
    b.sample.plan = wire::View(b.plan);  // the vector may have moved since ToWire
    Check(dds_write(controller_, &b.sample), "controller status");
  }
  for (const sleigh_Clock& c : batch.clocks) Check(dds_write(clock_, &c), "clock");
  for (dds_entity_t w : {state_, controller_, clock_}) dds_write_flush(w);
}

void DdsTransport::PublishState(const StateView& state) {
  if (filling_.state_count == filling_.states.size()) filling_.states.emplace_back();
  Batch::StateSample& b = filling_.states[filling_.state_count++];
  b.state = ToWire(state);
  // Copy the sequences: the view's memory is the instance's, reused next tick (<= 16 each).
  std::copy_n(b.state.shape._buffer, b.state.shape._length, b.values);
  std::copy_n(b.state.velocity._buffer, b.state.velocity._length, b.values + 16);
}

void DdsTransport::RegisterState(const std::string& id) {
  if (!registered_.insert(id).second) return;
  const auto key = KeyOnly<sleigh_State>(id);
  dds_instance_handle_t handle = DDS_HANDLE_NIL;
  const dds_return_t rc = dds_register_instance(state_, &handle, &key);
  if (rc != DDS_RETCODE_OK) registered_.erase(id);  // the next catalogue write tries again
  Check(rc, "state register");
}

void DdsTransport::PublishInstance(const protocol::InstanceInfo& instance) {
  Drain();
  wire::ToWire(instance, &info_buffer_);
  Check(dds_write(instances_, &info_buffer_.sample), "instance");
  RegisterState(instance.id);
}

void DdsTransport::RemoveInstance(const std::string& id) {
  Drain();                // no queued state may re-register the instance after its dispose
  registered_.erase(id);  // live ids only; a respawn registers again (the same entry, see .h)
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
  Drain();  // no queued state may follow the unregister (it would bring the instance back)
  registered_.erase(id);
  const auto info = KeyOnly<sleigh_InstanceInfo>(id);
  Check(dds_unregister_instance(instances_, &info), "instance unregister");
  const auto state = KeyOnly<sleigh_State>(id);
  Check(dds_unregister_instance(state_, &state), "state unregister");
  const auto status = KeyOnly<sleigh_ControllerStatus>(id);
  dds_instance_handle_t ih = dds_lookup_instance(controller_, &status);
  if (ih != DDS_HANDLE_NIL)
    Check(dds_unregister_instance_ih(controller_, ih), "controller unregister");
}

void DdsTransport::PublishControllerStatus(const std::string& id, double t,
                                           const control::ControllerStatus& status) {
  if (filling_.status_count == filling_.statuses.size()) filling_.statuses.emplace_back();
  wire::ToWire(id, t, status, &filling_.statuses[filling_.status_count++]);
}

void DdsTransport::PublishClock(const protocol::Clock& clock) {
  wire::WireBuffer<protocol::Clock> b;
  wire::ToWire(clock, &b);
  filling_.clocks.push_back(b.sample);
}

void DdsTransport::PublishEvent(const protocol::Event& event) {
  Drain();
  wire::WireBuffer<protocol::Event> e;
  wire::ToWire(event, &e);
  Check(dds_write(events_, &e.sample), "event");
  const std::string who = event.id.empty() ? "" : "[" + event.id + "] ";
  const char* kind = protocol::ToString(event.kind);
  // A flood of one kind of event about one instance is logged a few lines a second (the event
  // topic carries every one).
  const LogLimiter::Verdict verdict =
      log_limiter_.Admit(std::string(kind) + "/" + event.id, event.wall_time);
  if (!verdict.log) return;
  const std::string more = verdict.suppressed == 0 ? ""
                                                   : " (" + std::to_string(verdict.suppressed) +
                                                         " similar lines suppressed)";
  switch (event.severity) {
    case Severity::kInfo:
      spdlog::info("{}{}: {}{}", who, kind, event.text, more);
      break;
    case Severity::kWarning:
      spdlog::warn("{}{}: {}{}", who, kind, event.text, more);
      break;
    case Severity::kError:
      spdlog::error("{}{}: {}{}", who, kind, event.text, more);
      break;
  }
}

template <class T>
void DdsTransport::Write(const T& record) {
  wire::WireBuffer<T> b;
  wire::ToWire(record, &b);
  Check(dds_write(records_[static_cast<int>(wire::TopicOf<T>::kTopic)], &b.sample), T::kTopic);
}

void DdsTransport::WatchName(dds_entity_t participant, const std::string& name) {
  dds_instance_handle_t own = 0;
  Check(dds_get_instance_handle(records_[static_cast<int>(wire::Topic::kServers)], &own),
        "server info writer");
  name_watch_ = std::make_unique<NameWatch>(participant, name, own);
}

void DdsTransport::Publish(const protocol::Record& record) {
  Drain();
  if (const auto* info = std::get_if<protocol::ServerInfo>(&record);
      info != nullptr && name_watch_ != nullptr) {
    if (const int others = name_watch_->Poll(); others > 0) {
      protocol::Event e;
      e.server = info->name;
      e.severity = Severity::kError;
      e.kind = EventKind::kWorldChanged;
      e.code = ErrorCode::kDuplicateId;
      e.text = "another server named '" + info->name +
               "' is on this domain: requests to that name run on both and their spawns collide; "
               "stop one";
      PublishEvent(e);
    }
  }
  std::visit([this](const auto& r) { Write(r); }, record);
}

void DdsTransport::Reply(const RequestOrigin& origin, const protocol::Reply& reply) {
  Drain();
  wire::ToWire(reply, &reply_buffer_);
  std::copy(origin.client.begin(), origin.client.end(), std::begin(reply_buffer_.sample.client));
  reply_buffer_.sample.seq = origin.seq;
  Check(dds_write(reply_, &reply_buffer_.sample), "reply");
  spdlog::debug("reply seq {} op {}: {} {}", origin.seq, static_cast<int>(origin.op),
                protocol::ToString(reply.code), reply.message);
}

void DdsTransport::Flush() {
  Handover();  // the writer thread flushes the state, controller and clock writers
  for (dds_entity_t w : {instances_, events_, reply_}) dds_write_flush(w);
  for (dds_entity_t w : records_)
    if (w != 0) dds_write_flush(w);
}

}  // namespace sleigh::server::dds
