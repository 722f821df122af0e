// sleighd's DDS transport on real DDS (one process, a raw reader beside it): a killed instance's
// state and controller status are disposed, an id spawned again publishes again, a withdrawal
// lets no queued state follow its unregister, and the state writer holds each instance between
// writes from its catalogue entry on (dds_transport.h).
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>

#include "dds_test_env.h"
#include "sleigh.h"
#include "sleigh/server/dds/dds_transport.h"
#include "sleigh/wire/goal_wire.h"
#include "sleigh/wire/participant.h"
#include "sleigh/wire/topics.h"

namespace sleigh::server::dds {
namespace {

using namespace std::chrono_literals;

dds_entity_t Reader(dds_entity_t pp, wire::Topic t, const dds_topic_descriptor_t* desc) {
  auto tq = wire::MakeQos(t, wire::Endpoint::kTopic);
  const dds_entity_t topic = dds_create_topic(pp, desc, wire::TopicName(t), tq.get(), nullptr);
  auto rq = wire::MakeQos(t, wire::Endpoint::kReader);
  return dds_create_reader(pp, topic, rq.get(), nullptr);
}

// What a reader took for one id: valid samples, and whether a dispose came.
struct Seen {
  int samples = 0;
  bool disposed = false;
  bool unregistered = false;   // no writer left (NOT_ALIVE_NO_WRITERS)
  bool last_was_gone = false;  // the latest thing taken for the id was a dispose or unregister
};

// Takes everything from `reader` (samples of type Sample, keyed by `id`) for up to `limit`,
// until `done` holds.
template <class Sample>
Seen TakeUntil(dds_entity_t reader, const dds_topic_descriptor_t* desc, const std::string& id,
               std::chrono::milliseconds limit, const std::function<bool(const Seen&)>& done) {
  Seen seen;
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done(seen) && std::chrono::steady_clock::now() < end) {
    void* ptrs[8] = {};
    dds_sample_info_t infos[8];
    const dds_return_t n = dds_take(reader, ptrs, infos, 8, 8);  // loaned
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        // The instance state comes with the sample: an unregister after an unread sample adds no
        // sample of its own.
        if (id == static_cast<const Sample*>(ptrs[i])->id) {
          ++seen.samples;
          seen.last_was_gone = infos[i].instance_state != DDS_IST_ALIVE;
          if (infos[i].instance_state == DDS_IST_NOT_ALIVE_NO_WRITERS) seen.unregistered = true;
          if (infos[i].instance_state == DDS_IST_NOT_ALIVE_DISPOSED) seen.disposed = true;
        }
      } else if (infos[i].instance_state != DDS_IST_ALIVE) {
        Sample key{};
        if (dds_instance_get_key(reader, infos[i].instance_handle, &key) == DDS_RETCODE_OK &&
            id == key.id) {
          (infos[i].instance_state == DDS_IST_NOT_ALIVE_DISPOSED ? seen.disposed
                                                                 : seen.unregistered) = true;
          seen.last_was_gone = true;
        }
        dds_sample_free(&key, desc, DDS_FREE_CONTENTS);
      }
    }
    if (n > 0) dds_return_loan(reader, ptrs, n);
    if (n <= 0) std::this_thread::sleep_for(5ms);
  }
  return seen;
}

Seen States(dds_entity_t reader, const std::string& id, std::chrono::milliseconds limit,
            const std::function<bool(const Seen&)>& done) {
  return TakeUntil<sleigh_State>(reader, &sleigh_State_desc, id, limit, done);
}
Seen Statuses(dds_entity_t reader, const std::string& id, std::chrono::milliseconds limit,
              const std::function<bool(const Seen&)>& done) {
  return TakeUntil<sleigh_ControllerStatus>(reader, &sleigh_ControllerStatus_desc, id, limit, done);
}

class DdsTransportTest : public ::testing::Test {
 protected:
  void Publish(const std::string& id, bool with_status) {
    const double x[5] = {0.1, 0.2, 0.3, 0.4, 0.5};
    StateView v;
    v.id = &id;
    v.seq = ++seq_;
    v.t = 0.01 * static_cast<double>(seq_);
    v.x = x;
    v.nq = 3;
    v.nv = 2;
    transport_.PublishState(v);
    if (with_status) {
      control::ControllerStatus s;
      s.kind = "speed";
      s.method = "harmonic_balance";
      transport_.PublishControllerStatus(id, v.t, s);
    }
    transport_.Flush();
  }
  protocol::InstanceInfo Snapshot(const std::string& id) {
    protocol::InstanceInfo s;
    s.id = id;
    s.model = "viscous";
    return s;
  }

  wire::Participant participant_{sleigh::testing::TestDomain()};
  DdsTransport transport_{participant_.handle()};
  dds_entity_t states_ = Reader(participant_.handle(), wire::Topic::kState, &sleigh_State_desc);
  dds_entity_t statuses_ =
      Reader(participant_.handle(), wire::Topic::kController, &sleigh_ControllerStatus_desc);
  uint64_t seq_ = 0;
};

TEST_F(DdsTransportTest,
       AKilledInstanceIsDisposedOnBothWritersAndItsIdPublishesAgainWhenSpawnedAgain) {
  ASSERT_GT(states_, 0);
  ASSERT_GT(statuses_, 0);
  transport_.PublishInstance(Snapshot("a"));
  Publish("a", true);
  auto one_sample = [](const Seen& s) { return s.samples > 0; };
  EXPECT_EQ(States(states_, "a", 2000ms, one_sample).samples, 1);
  EXPECT_EQ(Statuses(statuses_, "a", 2000ms, one_sample).samples, 1);

  transport_.RemoveInstance("a");
  auto disposed = [](const Seen& s) { return s.disposed; };
  EXPECT_TRUE(States(states_, "a", 2000ms, disposed).disposed);
  EXPECT_TRUE(Statuses(statuses_, "a", 2000ms, disposed).disposed);

  // Spawned again (the id registers afresh): its states flow and a second kill disposes again.
  transport_.PublishInstance(Snapshot("a"));
  for (int k = 0; k < 2; ++k) {  // one at a time: the reader keeps the last sample of an instance
    Publish("a", false);
    EXPECT_EQ(States(states_, "a", 2000ms, one_sample).samples, 1);
  }
  transport_.RemoveInstance("a");
  EXPECT_TRUE(States(states_, "a", 2000ms, disposed).disposed);
}

// A spawn race lost (world.h): the state written this tick but not yet flushed goes out before
// the unregister, never after it (where it would bring the instance back to life).
TEST_F(DdsTransportTest, AWithdrawalSendsTheQueuedStateFirst) {
  transport_.PublishInstance(Snapshot("w"));
  Publish("w", false);
  EXPECT_EQ(States(states_, "w", 2000ms, [](const Seen& s) { return s.samples > 0; }).samples, 1);
  const double x[5] = {};
  const std::string id = "w";
  StateView v;
  v.id = &id;
  v.seq = ++seq_;
  v.x = x;
  v.nq = 3;
  v.nv = 2;
  transport_.PublishState(v);  // queued for this tick's Flush
  transport_.WithdrawInstance("w");
  transport_.Flush();
  const Seen seen = States(states_, "w", 500ms, [](const Seen&) { return false; });  // all of it
  EXPECT_EQ(seen.samples, 1);
  EXPECT_TRUE(seen.unregistered || seen.disposed);
  EXPECT_TRUE(seen.last_was_gone);
}

// With no reader anywhere in the process, only the transport's registration keeps an id's state
// instance in Cyclone's instance map between writes: from its catalogue entry on. Without it
// each write created and dropped the instance (and queued its free), which is what made sleighd's
// resident set creep at 1000 instances. (A state written without a catalogue entry is the
// control: it is gone again after its write.)
TEST(DdsTransportInstances, AStateInstanceStaysBetweenWritesFromItsCatalogueEntryOn) {
  wire::Participant participant(sleigh::testing::TestDomain());
  DdsTransport transport(participant.handle());
  auto known = [&](const std::string& id) {
    sleigh_State k{};
    wire::CopyBounded(k.id, id);
    return dds_lookup_instance(transport.state_writer(), &k) != DDS_HANDLE_NIL;
  };
  const double x[5] = {};
  auto publish = [&](const std::string& id) {
    StateView v;
    v.id = &id;
    v.x = x;
    v.nq = 3;
    v.nv = 2;
    transport.PublishState(v);
    transport.Flush();
    transport.Publish(protocol::ServerInfo{});  // waits until the writer thread has written
  };
  publish("loose");
  EXPECT_FALSE(known("loose"));
  protocol::InstanceInfo s;
  s.id = "r";
  s.model = "viscous";
  transport.PublishInstance(s);
  EXPECT_TRUE(known("r"));
  for (int k = 0; k < 3; ++k) publish("r");
  EXPECT_TRUE(known("r"));
  transport.PublishInstance(s);  // a catalogue refresh
  EXPECT_TRUE(known("r"));
}

}  // namespace
}  // namespace sleigh::server::dds
