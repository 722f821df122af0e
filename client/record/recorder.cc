#include "recorder.h"

#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "sleigh/record/recording.h"

namespace sleigh::record {
namespace {

using SteadyClock = std::chrono::steady_clock;

// "reliable transient-local keep-last 1", read back from the QoS the topic's writers use.
std::string QosText(wire::Topic topic) {
  const wire::QosPtr qos = wire::MakeQos(topic, wire::Endpoint::kWriter);
  dds_reliability_kind_t reliability;
  dds_duration_t blocking;
  dds_durability_kind_t durability;
  dds_history_kind_t history;
  int32_t depth = 0;
  std::string out;
  if (dds_qget_reliability(qos.get(), &reliability, &blocking))
    out += reliability == DDS_RELIABILITY_RELIABLE ? "reliable" : "best-effort";
  if (dds_qget_durability(qos.get(), &durability))
    out += durability == DDS_DURABILITY_TRANSIENT_LOCAL ? " transient-local"
           : durability == DDS_DURABILITY_VOLATILE      ? " volatile"
                                                        : " durable";
  if (dds_qget_history(qos.get(), &history, &depth))
    out += history == DDS_HISTORY_KEEP_ALL ? " keep-all" : " keep-last " + std::to_string(depth);
  return out;
}

// The reader's QoS: the topic's own, with a history deep enough to ride out a slow moment of the
// recorder (the reader's history is its own business; reliability and durability must match).
wire::QosPtr ReaderQos(wire::Topic topic) {
  wire::QosPtr qos = wire::MakeQos(topic, wire::Endpoint::kReader);
  switch (wire::kTopics[static_cast<int>(topic)].profile) {
    case wire::Profile::kStream:
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, kStreamDepth);
      break;
    case wire::Profile::kCatalogue:
    case wire::Profile::kAnnouncement:
    case wire::Profile::kTorque:
    case wire::Profile::kCommand:
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, kCommandDepth);
      break;
    case wire::Profile::kLog:      // keep-last kEventHistory already
    case wire::Profile::kRequest:  // keep-all already
      break;
  }
  return qos;
}

// The serialized sample of `sd` (encapsulation header + payload) appended to the writer as is.
void WriteSerdata(McapWriter& writer, uint16_t channel, uint64_t log_time, uint64_t publish_time,
                  ddsi_serdata* sd) {
  const uint32_t size = ddsi_serdata_size(sd);
  ddsrt_iovec_t iov;
  ddsi_serdata* ref = ddsi_serdata_to_ser_ref(sd, 0, size, &iov);
  struct Unref {
    ddsi_serdata* ref;
    ddsrt_iovec_t* iov;
    ~Unref() { ddsi_serdata_to_ser_unref(ref, iov); }
  } unref{ref, &iov};
  writer.Write(channel, log_time, publish_time, static_cast<const uint8_t*>(iov.iov_base),
               iov.iov_len);
}

// Serdata taken by dds_takecdr, unreferenced however the batch is left.
struct Batch {
  static constexpr int kSize = 256;
  ddsi_serdata* sd[kSize] = {nullptr};
  dds_sample_info_t info[kSize];
  int n = 0;
  ~Batch() {
    for (int i = 0; i < n; ++i) ddsi_serdata_unref(sd[i]);
  }
  int Take(dds_entity_t reader) {
    n = dds_takecdr(reader, sd, kSize, info, DDS_ANY_STATE);
    if (n < 0) {
      const int rc = n;
      n = 0;
      throw std::runtime_error("cannot take samples: " + wire::DdsError(rc));
    }
    return n;
  }
};

uint64_t PublishTime(const dds_sample_info_t& info, uint64_t log_time) {
  return info.source_timestamp > 0 ? static_cast<uint64_t>(info.source_timestamp) : log_time;
}

}  // namespace

Recorder::Recorder(int domain, const std::vector<const RecordedTopic*>& topics, McapWriter& writer)
    : writer_(writer), participant_(domain) {
  const dds_entity_t pp = participant_.handle();
  waitset_ = dds_create_waitset(pp);
  if (waitset_ < 0)
    throw std::runtime_error("cannot create a waitset: " + wire::DdsError(waitset_));
  std::map<std::string, uint16_t> schemas;  // one per IDL type
  auto schema = [&](const dds_topic_descriptor_t* d) {
    auto [it, fresh] = schemas.emplace(d->m_typename, 0);
    if (fresh) it->second = writer_.AddSchema(d->m_typename, "omgidl", SleighIdl());
    return it->second;
  };
  for (const RecordedTopic* t : topics) {
    const dds_entity_t topic = wire::MakeTopic(pp, t->topic, t->descriptor);
    const wire::QosPtr qos = ReaderQos(t->topic);
    const dds_entity_t reader = dds_create_reader(pp, topic, qos.get(), nullptr);
    if (reader < 0)
      throw std::runtime_error("cannot create a reader of " + t->name + ": " +
                               wire::DdsError(reader));
    const dds_entity_t cond = dds_create_readcondition(reader, DDS_ANY_STATE);
    if (cond < 0 || dds_waitset_attach(waitset_, cond, reader) < 0)
      throw std::runtime_error("cannot wait for " + t->name);
    const Metadata meta{{"dds_topic", t->name},
                        {"dds_type", t->descriptor->m_typename},
                        {"qos", QosText(t->topic)}};
    readers_.push_back(
        {t, reader, writer_.AddChannel(schema(t->descriptor), t->name, "cdr", meta)});
    if (t->topic == wire::Topic::kInstances) {
      const uint16_t s = schema(t->descriptor);
      disposed_channel_ = writer_.AddChannel(
          s, kInstancesDisposed, "cdr", {{"dds_topic", t->name}, {"instance_state", "disposed"}});
      no_writers_channel_ =
          writer_.AddChannel(s, kInstancesNoWriters, "cdr",
                             {{"dds_topic", t->name}, {"instance_state", "no_writers"}});
      totals_.per_topic[kInstancesDisposed] = totals_.per_topic[kInstancesNoWriters] = 0;
    }
  }
}

Recorder::~Recorder() = default;  // deleting the participant deletes its readers and waitset

uint64_t Recorder::Now() {
  const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::system_clock::now().time_since_epoch());
  last_time_ = std::max(last_time_, static_cast<uint64_t>(now.count()));
  return last_time_;
}

void Recorder::Take(Reader& r) {
  if (r.topic->topic == wire::Topic::kInstances) return TakeCatalogue(r);
  for (;;) {
    Batch b;
    if (b.Take(r.reader) == 0) return;
    const uint64_t now = Now();
    for (int i = 0; i < b.n; ++i) {
      if (!b.info[i].valid_data) continue;  // an instance state change: only the catalogue's matter
      WriteSerdata(writer_, r.channel, now, PublishTime(b.info[i], now), b.sd[i]);
      ++r.received;
    }
    if (b.n < Batch::kSize) return;
  }
}

// Entries as they come, and an entry that leaves (disposed by a kill, or no writers when its
// server went) as its last sample again on a channel of its own. The instance state a sample
// carries is the instance's state when taken, so a leaving is written after the batch's last
// sample of that instance.
void Recorder::TakeCatalogue(Reader& r) {
  for (;;) {
    Batch b;
    if (b.Take(r.reader) == 0) return;
    const uint64_t now = Now();
    std::map<dds_instance_handle_t, dds_instance_state_t> leaving;
    for (int i = 0; i < b.n; ++i) {
      const dds_sample_info_t& info = b.info[i];
      if (info.valid_data) {
        WriteSerdata(writer_, r.channel, now, PublishTime(info, now), b.sd[i]);
        ++r.received;
        ddsrt_iovec_t iov;
        const uint32_t size = ddsi_serdata_size(b.sd[i]);
        ddsi_serdata* ref = ddsi_serdata_to_ser_ref(b.sd[i], 0, size, &iov);
        const auto* p = static_cast<const uint8_t*>(iov.iov_base);
        last_entry_[info.instance_handle].assign(p, p + iov.iov_len);
        ddsi_serdata_to_ser_unref(ref, &iov);
      }
      if (info.instance_state == DDS_IST_ALIVE)
        leaving.erase(info.instance_handle);
      else
        leaving[info.instance_handle] = info.instance_state;
    }
    for (const auto& [handle, state] : leaving) {
      const auto last = last_entry_.find(handle);
      if (last == last_entry_.end()) continue;  // it left before we saw it
      const bool disposed = state == DDS_IST_NOT_ALIVE_DISPOSED;
      writer_.Write(disposed ? disposed_channel_ : no_writers_channel_, now, now,
                    last->second.data(), last->second.size());
      ++totals_.per_topic[disposed ? kInstancesDisposed : kInstancesNoWriters];
      last_entry_.erase(last);
    }
    if (b.n < Batch::kSize) return;
  }
}

uint64_t Recorder::Lost() const {
  uint64_t lost = 0;
  for (const Reader& r : readers_) {
    dds_sample_lost_status_t l{};
    dds_sample_rejected_status_t j{};
    if (dds_get_sample_lost_status(r.reader, &l) == DDS_RETCODE_OK) lost += l.total_count;
    if (dds_get_sample_rejected_status(r.reader, &j) == DDS_RETCODE_OK) lost += j.total_count;
  }
  return lost;
}

void Recorder::Run(const std::atomic<bool>& stop, double duration, double progress_period,
                   const std::function<void(const RecorderProgress&)>& progress) {
  started_ = SteadyClock::now();
  const auto seconds = [](double s) {
    return std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s));
  };
  const auto end = duration >= 0.0 ? started_ + seconds(duration) : SteadyClock::time_point::max();
  auto next_progress =
      progress_period > 0.0 ? started_ + seconds(progress_period) : SteadyClock::time_point::max();
  auto update = [&] {
    totals_.elapsed = std::chrono::duration<double>(SteadyClock::now() - started_).count();
    totals_.received = 0;
    for (const Reader& r : readers_) {
      totals_.per_topic[r.topic->name] = r.received;
      totals_.received += r.received;
    }
    for (const char* leaving :
         {kInstancesDisposed, kInstancesNoWriters})  // only with the catalogue
      if (const auto it = totals_.per_topic.find(leaving); it != totals_.per_topic.end())
        totals_.received += it->second;
    totals_.written = writer_.stats();
    totals_.lost = Lost();
  };
  while (!stop) {
    const auto now = SteadyClock::now();
    if (now >= end) break;
    const auto wake = std::min({now + kWake, end, next_progress});
    dds_waitset_wait(waitset_, nullptr, 0,
                     std::chrono::duration_cast<std::chrono::nanoseconds>(wake - now).count());
    for (Reader& r : readers_) Take(r);
    writer_.Tick(Now());
    if (SteadyClock::now() >= next_progress) {
      update();
      progress(totals_);
      next_progress += seconds(progress_period);
    }
  }
  for (Reader& r : readers_) Take(r);
  writer_.Close();
  update();
}

}  // namespace sleigh::record
