#include "sleigh/server/dds/name_check.h"

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "sleigh/wire/loan.h"
#include "sleigh/wire/participant.h"
#include "sleigh/wire/topics.h"

namespace sleigh::server::dds {
namespace {

constexpr int kBatch = 16;

dds_entity_t ServerInfoReader(dds_entity_t participant) {
  const dds_entity_t topic =
      wire::MakeTopic(participant, wire::Topic::kServers, &sleigh_ServerInfo_desc);
  auto qos = wire::MakeQos(wire::Topic::kServers, wire::Endpoint::kReader);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos.get(), nullptr);
  if (reader < 0)
    throw std::runtime_error("cannot create a sleigh/servers reader: " + wire::DdsError(reader));
  return reader;
}

// Calls f(info) for every valid sample of `name` taken from `reader`.
template <class F>
void TakeNamed(dds_entity_t reader, const std::string& name, F f) {
  for (;;) {
    void* buf[kBatch] = {nullptr};
    dds_sample_info_t info[kBatch];
    const int n = dds_take(reader, buf, info, kBatch, kBatch);
    if (n <= 0) return;
    const wire::Loan loan(reader, buf, n);
    for (int i = 0; i < n; ++i)
      if (info[i].valid_data && name == static_cast<const sleigh_ServerInfo*>(buf[i])->name)
        f(info[i]);
    if (n < kBatch) return;
  }
}

}  // namespace

bool LiveServerNamed(dds_entity_t participant, const std::string& name, double window) {
  const dds_entity_t reader = ServerInfoReader(participant);
  const dds_time_t start = dds_time();
  bool live = false;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(window);
  while (!live && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    // Written since we began listening: that server is alive now (same host clock; across hosts
    // a skew shorter than the window still leaves the server's next sample inside it).
    TakeNamed(reader, name, [&](const dds_sample_info_t& info) {
      live = live || info.source_timestamp >= start;
    });
  }
  dds_delete(reader);
  return live;
}

NameWatch::NameWatch(dds_entity_t participant, std::string name, dds_instance_handle_t own_writer)
    : name_(std::move(name)), own_writer_(own_writer), reader_(ServerInfoReader(participant)) {}

NameWatch::~NameWatch() { dds_delete(reader_); }

int NameWatch::Poll() {
  int others = 0;
  TakeNamed(reader_, name_, [&](const dds_sample_info_t& info) {
    others += info.publication_handle != own_writer_;
  });
  return others;
}

}  // namespace sleigh::server::dds
