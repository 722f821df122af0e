#include "sleigh/server/dds/dds_inputs.h"

#include <spdlog/spdlog.h>

#include <cstring>
#include <stdexcept>

#include "sleigh/wire/loan.h"
#include "sleigh/wire/participant.h"
#include "sleigh/wire/topics.h"
#include "sleigh/server/dds/translate.h"

namespace sleigh::server::dds {
namespace {

using wire::Endpoint;
using wire::Topic;

constexpr int kBatch = 64;  // samples taken per call

dds_entity_t MakeReader(dds_entity_t participant, dds_entity_t subscriber, Topic t,
                        const dds_topic_descriptor_t* desc) {
  const dds_entity_t topic = wire::MakeTopic(participant, t, desc);
  auto qos = wire::MakeQos(t, Endpoint::kReader);
  const dds_entity_t reader = dds_create_reader(subscriber, topic, qos.get(), nullptr);
  if (reader < 0)
    throw std::runtime_error(std::string("cannot create reader for ") + wire::TopicName(t) + ": " +
                             wire::DdsError(reader));
  return reader;
}

using wire::Loan;

// Takes everything available from `reader` in batches and calls f(sample, info) for each.
template <class Sample, class F>
void TakeAll(dds_entity_t reader, F f) {
  for (;;) {
    void* buf[kBatch] = {nullptr};
    dds_sample_info_t info[kBatch];
    const int n = dds_take(reader, buf, info, kBatch, kBatch);
    if (n <= 0) return;
    const Loan loan(reader, buf, n);
    for (int i = 0; i < n; ++i) f(*static_cast<const Sample*>(buf[i]), info[i]);
    if (n < kBatch) return;
  }
}

}  // namespace

DdsInputs::DdsInputs(dds_entity_t participant, std::string server_name, Post post, Fatal fatal)
    : server_(std::move(server_name)), post_(std::move(post)), fatal_(std::move(fatal)) {
  subscriber_ = dds_create_subscriber(participant, nullptr, nullptr);
  if (subscriber_ < 0) throw std::runtime_error("cannot create subscriber: " + wire::DdsError(subscriber_));
  request_ = MakeReader(participant, subscriber_, Topic::kRequest, &sleigh_Request_desc);
  admin_ = MakeReader(participant, subscriber_, Topic::kAdmin, &sleigh_Request_desc);
  torque_ = MakeReader(participant, subscriber_, Topic::kTorque, &sleigh_TorqueCommand_desc);
  // Two ways to learn that a torque writer is gone: the instance turning NOT_ALIVE (an invalid
  // sample, taken below) and the reader's liveliness-changed status, which names the writer
  // (last_publication_handle). The second was added when killed writers seemed to lapse without
  // any NOT_ALIVE sample (most likely another process on the domain writing the same instances);
  // it is cheap and does not depend on sample bookkeeping. Both post TorqueWriterLost; the core
  // takes the second as a no-op.
  dds_listener_t* listener = dds_create_listener(this);
  dds_lset_liveliness_changed(listener, &DdsInputs::OnLivelinessChanged);
  const dds_return_t set = dds_set_listener(torque_, listener);
  dds_delete_listener(listener);
  if (set < 0) throw std::runtime_error("cannot listen to torque writer liveliness: " + wire::DdsError(set));
  goal_ = MakeReader(participant, subscriber_, Topic::kGoal, &sleigh_Goal_desc);
  catalogue_ = MakeReader(participant, subscriber_, Topic::kInstances, &sleigh_InstanceInfo_desc);
  waitset_ = dds_create_waitset(participant);
  guard_ = dds_create_guardcondition(participant);
  if (waitset_ < 0 || guard_ < 0) throw std::runtime_error("cannot create the input waitset");
  // Wake on any sample, data or instance-state change (torque NOT_ALIVE_NO_WRITERS).
  for (dds_entity_t reader : {request_, admin_, torque_, goal_, catalogue_}) {
    const dds_entity_t cond = dds_create_readcondition(reader, DDS_ANY_STATE);
    if (cond < 0 || dds_waitset_attach(waitset_, cond, reader) < 0)
      throw std::runtime_error("cannot attach a read condition");
  }
  if (dds_waitset_attach(waitset_, guard_, guard_) < 0) throw std::runtime_error("cannot attach the guard");
}

DdsInputs::~DdsInputs() {
  Stop();
  dds_set_listener(torque_, nullptr);  // no callback into a half-destroyed object
  dds_delete(waitset_);
  dds_delete(guard_);
  dds_delete(subscriber_);
}

void DdsInputs::Start() { thread_ = std::thread([this] { Run(); }); }

void DdsInputs::Stop() {
  if (!thread_.joinable()) return;
  dds_set_guardcondition(guard_, true);
  thread_.join();
}

void DdsInputs::Run() {
  for (;;) {
    dds_attach_t triggered[6];
    const dds_return_t n = dds_waitset_wait(waitset_, triggered, 6, DDS_INFINITY);
    if (n < 0) {
      const std::string reason = "input waitset failed: " + wire::DdsError(n);
      spdlog::error("{}; no more requests, torques or goals can be read", reason);
      if (fatal_) fatal_(reason);
      return;
    }
    bool stop = false;
    TakeCatalogue();  // first, whatever woke us (see the header)
    for (dds_return_t i = 0; i < n; ++i) {
      const auto which = static_cast<dds_entity_t>(triggered[i]);
      if (which == guard_) stop = true;
      else if (which == request_) TakeRequests(request_, Topic::kRequest);
      else if (which == admin_) TakeRequests(admin_, Topic::kAdmin);
      else if (which == torque_) TakeTorque();
      else if (which == goal_) TakeGoals();
    }
    if (stop) return;
  }
}

template <class Make>
void DdsInputs::PostGuarded(const char* what, const std::optional<RequestOrigin>& origin, Make make) {
  try {
    post_(make());
    return;
  } catch (const std::exception& e) {
    spdlog::error("{} could not be taken: {}", what, e.what());
    try {
      post_({InvalidCommand{ErrorCode::kInternal, std::string(what) + " could not be taken: " + e.what()}, origin});
    } catch (const std::exception& again) {
      spdlog::error("and its error could not be posted either: {}", again.what());
    }
  }
}

void DdsInputs::TakeCatalogue() {
  TakeAll<sleigh_InstanceInfo>(catalogue_, [&](const sleigh_InstanceInfo& i, const dds_sample_info_t& info) {
    if (info.valid_data) {
      if (server_ == i.server) return;  // our own entry
      PostGuarded("catalogue entry", std::nullopt, [&] { return Envelope{CatalogueEntry{i.id, i.server}, std::nullopt}; });
    } else if (info.instance_state != DDS_IST_ALIVE) {
      PostGuarded("catalogue entry", std::nullopt, [&] { return Envelope{CatalogueEntry{i.id, ""}, std::nullopt}; });
    }
  });
}

void DdsInputs::TakeRequests(dds_entity_t reader, Topic topic) {
  TakeAll<sleigh_Request>(reader, [&](const sleigh_Request& r, const dds_sample_info_t& info) {
    if (!info.valid_data) return;
    if (r.server[0] != '\0' && server_ != r.server) return;  // addressed to another server
    spdlog::debug("request seq {} op {} on {}", r.seq, static_cast<int>(r.body._d), wire::TopicName(topic));
    const auto op = static_cast<protocol::Op>(r.body._d);
    const bool known = r.body._d >= 0 && r.body._d < static_cast<int>(protocol::kOpCount);
    if (known && op != protocol::Op::kList && wire::RequestTopic(op) != topic) {
      // The topic is the role boundary (wire::RequestTopic): an op on the other topic is refused,
      // or an operator could spawn through sleigh/request.
      const std::string why = std::string(protocol::ToString(op)) + " is a request for " +
                              wire::TopicName(wire::RequestTopic(op)) + ", not " + wire::TopicName(topic);
      PostGuarded("request", OriginOf(r), [&] { return Envelope{InvalidCommand{ErrorCode::kBadRequest, why}, OriginOf(r)}; });
      return;
    }
    PostGuarded("request", OriginOf(r), [&] { return FromWire(r); });
  });
}

void DdsInputs::TakeTorque() {
  TakeAll<sleigh_TorqueCommand>(torque_, [&](const sleigh_TorqueCommand& t, const dds_sample_info_t& info) {
    if (info.valid_data) {
      {  // before the post: a loss reported in between must find the writer
        std::lock_guard<std::mutex> lock(writers_mu_);
        writer_ids_[info.publication_handle].insert(t.id);
      }
      PostGuarded("torque command", std::nullopt, [&] { return FromWire(t); });
    }
    // A writer that lapses while its last sample is still unread marks that sample, not a new
    // invalid one: the loss can come with valid data too.
    if (info.instance_state != DDS_IST_ALIVE) {
      spdlog::debug("torque writer of '{}' gone ({})", t.id,
                    info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED ? "disposed" : "no writers");
      PostGuarded("torque writer loss", std::nullopt, [&] { return Envelope{TorqueWriterLost{t.id}, std::nullopt}; });
    }
  });
}

void DdsInputs::OnLivelinessChanged(dds_entity_t, const dds_liveliness_changed_status_t status, void* self) {
  try {  // a C callback on Cyclone's thread: nothing may escape it
    if (status.not_alive_count_change > 0 || status.alive_count_change < 0)
      static_cast<DdsInputs*>(self)->WriterNotAlive(status.last_publication_handle);
  } catch (const std::exception& e) {
    spdlog::error("torque writer liveliness change could not be handled: {}", e.what());
  } catch (...) {
    spdlog::error("torque writer liveliness change could not be handled");
  }
}

void DdsInputs::WriterNotAlive(dds_instance_handle_t writer) {
  std::set<std::string> ids;
  {
    std::lock_guard<std::mutex> lock(writers_mu_);
    const auto it = writer_ids_.find(writer);
    if (it == writer_ids_.end()) return;
    ids = std::move(it->second);
    writer_ids_.erase(it);  // if it comes back and writes again, it is tracked again
    // An instance another live writer still drives has not lost its torque writer.
    for (const auto& [other, written] : writer_ids_)
      for (const std::string& id : written) ids.erase(id);
  }
  for (const std::string& id : ids) {
    spdlog::debug("torque writer of '{}' not alive (liveliness status)", id);
    PostGuarded("torque writer loss", std::nullopt, [&] { return Envelope{TorqueWriterLost{id}, std::nullopt}; });
  }
}

void DdsInputs::TakeGoals() {
  TakeAll<sleigh_Goal>(goal_, [&](const sleigh_Goal& g, const dds_sample_info_t& info) {
    if (info.valid_data) PostGuarded("goal", std::nullopt, [&] { return FromWire(g); });
  });
}

}  // namespace sleigh::server::dds
