#include "sleigh/server/dds/dds_inputs.h"

#include <spdlog/spdlog.h>

#include <cstring>
#include <stdexcept>

#include "sleigh/server/dds/translate.h"
#include "sleigh/wire/loan.h"
#include "sleigh/wire/participant.h"
#include "sleigh/wire/raw_enum.h"
#include "sleigh/wire/topics.h"

namespace sleigh::server::dds {
namespace {

using wire::Endpoint;
using wire::Topic;

constexpr int kBatch = 64;  // samples taken per call

dds_entity_t MakeReader(dds_entity_t participant, dds_entity_t subscriber, Topic t,
                        const dds_topic_descriptor_t* desc,
                        const dds_listener_t* listener = nullptr) {
  const dds_entity_t topic = wire::MakeTopic(participant, t, desc);
  auto qos = wire::MakeQos(t, Endpoint::kReader);
  const dds_entity_t reader = dds_create_reader(subscriber, topic, qos.get(), listener);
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
  if (subscriber_ < 0)
    throw std::runtime_error("cannot create subscriber: " + wire::DdsError(subscriber_));
  request_ = MakeReader(participant, subscriber_, Topic::kRequest, &sleigh_Request_desc);
  admin_ = MakeReader(participant, subscriber_, Topic::kAdmin, &sleigh_Request_desc);
  // Two ways to learn that a torque writer is gone (see the header): the instance turning
  // NOT_ALIVE (a sample, taken below) and the liveliness-changed status, which names the writer
  // and is the only sign of a writer that never wrote. The listener comes with the reader, so
  // no writer is discovered before it listens. Both post TorqueWriterLost; the core takes a
  // second one as a no-op.
  dds_listener_t* listener = dds_create_listener(this);
  dds_lset_liveliness_changed(listener, &DdsInputs::OnLivelinessChanged);
  writer_change_ = dds_create_guardcondition(participant);
  if (writer_change_ < 0) throw std::runtime_error("cannot create the input waitset");
  try {
    torque_ =
        MakeReader(participant, subscriber_, Topic::kTorque, &sleigh_TorqueCommand_desc, listener);
  } catch (...) {
    dds_delete_listener(listener);
    throw;
  }
  dds_delete_listener(listener);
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
  if (dds_waitset_attach(waitset_, guard_, guard_) < 0 ||
      dds_waitset_attach(waitset_, writer_change_, writer_change_) < 0)
    throw std::runtime_error("cannot attach the guard");
}

DdsInputs::~DdsInputs() {
  Stop();
  dds_set_listener(torque_, nullptr);  // no callback into a half-destroyed object
  dds_delete(waitset_);
  dds_delete(guard_);
  dds_delete(writer_change_);
  dds_delete(subscriber_);
}

void DdsInputs::Start() {
  thread_ = std::thread([this] { Run(); });
}

void DdsInputs::Stop() {
  if (!thread_.joinable()) return;
  dds_set_guardcondition(guard_, true);
  thread_.join();
}

void DdsInputs::Run() {
  for (;;) {
    dds_attach_t triggered[7];
    const dds_return_t n = dds_waitset_wait(waitset_, triggered, 7, DDS_INFINITY);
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
      if (which == guard_)
        stop = true;
      else if (which == request_)
        TakeRequests(request_, Topic::kRequest);
      else if (which == admin_)
        TakeRequests(admin_, Topic::kAdmin);
      else if (which == torque_)
        TakeTorque();
      else if (which == goal_)
        TakeGoals();
    }
    // After the samples: a writer's samples taken in this round are its own before its loss.
    TakeWriterChanges();
    if (stop) return;
  }
}

template <class Make>
void DdsInputs::PostGuarded(const char* what, const std::optional<RequestOrigin>& origin,
                            Make make) {
  try {
    post_(make());
    return;
  } catch (const std::exception& e) {
    spdlog::error("{} could not be taken: {}", what, e.what());
    try {
      post_({InvalidCommand{ErrorCode::kInternal,
                            std::string(what) + " could not be taken: " + e.what()},
             origin});
    } catch (const std::exception& again) {
      spdlog::error("and its error could not be posted either: {}", again.what());
    }
  }
}

void DdsInputs::TakeCatalogue() {
  TakeAll<sleigh_InstanceInfo>(
      catalogue_, [&](const sleigh_InstanceInfo& i, const dds_sample_info_t& info) {
        if (info.valid_data) {
          if (server_ == i.server) return;  // our own entry
          PostGuarded("catalogue entry", std::nullopt, [&] {
            return Envelope{CatalogueEntry{i.id, i.server, i.spawned_utc}, std::nullopt};
          });
        } else if (info.instance_state != DDS_IST_ALIVE) {
          PostGuarded("catalogue entry", std::nullopt, [&] {
            return Envelope{CatalogueEntry{i.id, ""}, std::nullopt};
          });
        }
      });
}

void DdsInputs::TakeRequests(dds_entity_t reader, Topic topic) {
  TakeAll<sleigh_Request>(reader, [&](const sleigh_Request& r, const dds_sample_info_t& info) {
    if (!info.valid_data) return;
    if (r.server[0] != '\0' && server_ != r.server) return;  // addressed to another server
    const int32_t d = wire::RawEnum(r.body._d);
    spdlog::debug("request seq {} op {} on {}", r.seq, d, wire::TopicName(topic));
    const auto op = static_cast<protocol::Op>(d);
    const bool known = d >= 0 && d < static_cast<int>(protocol::kOpCount);
    // kNone (no body) is refused as such on either topic (translate.cc).
    if (known && op != protocol::Op::kList && op != protocol::Op::kNone &&
        wire::RequestTopic(op) != topic) {
      // The topic is the role boundary (wire::RequestTopic): an op on the other topic is refused,
      // or an operator could spawn through sleigh/request.
      const std::string why = std::string(protocol::ToString(op)) + " is a request for " +
                              wire::TopicName(wire::RequestTopic(op)) + ", not " +
                              wire::TopicName(topic);
      PostGuarded("request", OriginOf(r), [&] {
        return Envelope{InvalidCommand{ErrorCode::kBadRequest, why}, OriginOf(r)};
      });
      return;
    }
    PostGuarded("request", OriginOf(r), [&] {
      Envelope e = FromWire(r);
      NoteRegistration(e, info.publication_handle);
      return e;
    });
  });
}

void DdsInputs::TakeTorque() {
  TakeAll<sleigh_TorqueCommand>(torque_, [&](const sleigh_TorqueCommand& t,
                                             const dds_sample_info_t& info) {
    if (info.valid_data) {
      const dds_instance_handle_t w = info.publication_handle;
      writers_.Wrote(w, writers_.Knows(w) ? 0 : ParticipantOf(torque_, w), t.id);
      PostGuarded("torque command", std::nullopt, [&] { return FromWire(t); });
    }
    // A writer that lapses while its last sample is still unread marks that sample, not a new
    // invalid one: the loss can come with valid data too.
    if (info.instance_state != DDS_IST_ALIVE) {
      spdlog::debug("torque writer of '{}' gone ({})", t.id,
                    info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED ? "disposed" : "no writers");
      PostGuarded("torque writer loss", std::nullopt, [&] {
        return Envelope{TorqueWriterLost{t.id}, std::nullopt};
      });
    }
  });
}

void DdsInputs::OnLivelinessChanged(dds_entity_t, const dds_liveliness_changed_status_t status,
                                    void* self) {
  // One change per call (see the header): which one, from its change fields.
  Liveliness change;
  if (status.alive_count_change > 0)
    change = Liveliness::kAlive;  // discovered, or alive again
  else if (status.not_alive_count_change > 0)
    change = Liveliness::kNotAlive;  // lapsed
  else if (status.alive_count_change < 0 || status.not_alive_count_change < 0)
    change = Liveliness::kGone;
  else
    return;  // no change
  try {      // a C callback on Cyclone's thread: nothing may escape it
    auto* inputs = static_cast<DdsInputs*>(self);
    {
      std::lock_guard<std::mutex> lock(inputs->changes_mu_);
      inputs->changes_.emplace_back(change, status.last_publication_handle);
    }
    dds_set_guardcondition(inputs->writer_change_, true);
  } catch (const std::exception& e) {
    spdlog::error("torque writer liveliness change could not be handled: {}", e.what());
  } catch (...) {
    spdlog::error("torque writer liveliness change could not be handled");
  }
}

void DdsInputs::TakeWriterChanges() {
  bool triggered = false;
  dds_take_guardcondition(writer_change_, &triggered);
  std::vector<std::pair<Liveliness, dds_instance_handle_t>> changes;
  {
    std::lock_guard<std::mutex> lock(changes_mu_);
    changes.swap(changes_);
  }
  for (const auto& [change, writer] : changes) {
    switch (change) {
      case Liveliness::kAlive:
        writers_.Alive(writer, ParticipantOf(torque_, writer));
        break;
      case Liveliness::kNotAlive:
        PostLost(writers_.NotAlive(writer), "liveliness lapsed");
        break;
      case Liveliness::kGone:
        PostLost(writers_.Gone(writer), "gone");
        break;
    }
  }
}

void DdsInputs::PostLost(const std::vector<std::string>& ids, const char* why) {
  for (const std::string& id : ids) {
    spdlog::debug("torque writer of '{}' {} (liveliness status)", id, why);
    PostGuarded("torque writer loss", std::nullopt, [&] {
      return Envelope{TorqueWriterLost{id}, std::nullopt};
    });
  }
}

void DdsInputs::NoteRegistration(const Envelope& envelope, dds_instance_handle_t request_writer) {
  const auto* fleet = std::get_if<FleetCommand>(&envelope.command);
  if (fleet == nullptr) return;
  if (const auto* r = std::get_if<RegisterControllerCommand>(fleet))
    writers_.Registered(ParticipantOf(request_, request_writer), r->id);
  else if (const auto* u = std::get_if<UnregisterControllerCommand>(fleet))
    writers_.Unregistered(ParticipantOf(request_, request_writer), u->id);
}

TorqueWriters::Participant DdsInputs::ParticipantOf(dds_entity_t reader,
                                                    dds_instance_handle_t writer) {
  dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, writer);
  if (endpoint == nullptr) return 0;
  const TorqueWriters::Participant p = endpoint->participant_instance_handle;
  dds_builtintopic_free_endpoint(endpoint);
  return p;
}

void DdsInputs::TakeGoals() {
  TakeAll<sleigh_Goal>(goal_, [&](const sleigh_Goal& g, const dds_sample_info_t& info) {
    if (info.valid_data) PostGuarded("goal", std::nullopt, [&] { return FromWire(g); });
  });
}

}  // namespace sleigh::server::dds
