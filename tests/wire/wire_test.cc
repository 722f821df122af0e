// The wire contract on real Cyclone DDS (loopback, one process): every topic's reader and writer
// QoS match, transient-local late joiners see the fleet as it is and the last kEventHistory
// events (the durability-service trap of guide §3.1), and IDL bounds are enforced at the writer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dds_test_env.h"
#include "sleigh.h"
#include "sleigh/wire/participant.h"
#include "sleigh/wire/security.h"
#include "sleigh/wire/topics.h"

namespace sleigh::wire {
namespace {

using namespace std::chrono_literals;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Polls until `ok()` or 5 s; true when it became true.
template <class F>
bool WaitFor(F ok) {
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return ok();
}

bool Matched(dds_entity_t writer, uint32_t count) {
  dds_publication_matched_status_t st;
  return dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK &&
         st.current_count >= count;
}

class WireTest : public ::testing::Test {
 protected:
  Participant participant_{sleigh::testing::TestDomain()};
  dds_entity_t pp() const { return participant_.handle(); }

  dds_entity_t MakeTopic(Topic t, const dds_topic_descriptor_t* desc) {
    auto qos = MakeQos(t, Endpoint::kTopic);
    const dds_entity_t topic = dds_create_topic(pp(), desc, TopicName(t), qos.get(), nullptr);
    EXPECT_GT(topic, 0) << TopicName(t) << ": " << DdsError(topic);
    return topic;
  }
  dds_entity_t MakeWriter(Topic t, dds_entity_t topic) {
    auto qos = MakeQos(t, Endpoint::kWriter);
    const dds_entity_t w = dds_create_writer(pp(), topic, qos.get(), nullptr);
    EXPECT_GT(w, 0) << DdsError(w);
    return w;
  }
  dds_entity_t MakeReader(Topic t, dds_entity_t topic) {
    auto qos = MakeQos(t, Endpoint::kReader);
    const dds_entity_t r = dds_create_reader(pp(), topic, qos.get(), nullptr);
    EXPECT_GT(r, 0) << DdsError(r);
    return r;
  }
};

TEST(BuiltInConfig, IsTheShippedLoopbackFile) {
  const std::string file = ReadFile(SLEIGH_SOURCE_DIR "/server/config/cyclonedds-loopback.xml");
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(file, BuiltInLoopbackConfig());
  const std::string xml = BuiltInLoopbackConfig();
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\" multicast=\"false\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
}

TEST_F(WireTest, EveryTopicsReaderMatchesItsWriter) {
  const std::vector<std::pair<Topic, const dds_topic_descriptor_t*>> topics{
      {Topic::kState, &sleigh_State_desc},
      {Topic::kInstances, &sleigh_InstanceInfo_desc},
      {Topic::kTorque, &sleigh_TorqueCommand_desc},
      {Topic::kGoal, &sleigh_Goal_desc},
      {Topic::kRequest, &sleigh_Request_desc},
      {Topic::kReply, &sleigh_Reply_desc},
      {Topic::kClock, &sleigh_Clock_desc},
      {Topic::kController, &sleigh_ControllerStatus_desc},
      {Topic::kEvents, &sleigh_Event_desc},
      {Topic::kServers, &sleigh_ServerInfo_desc},
      {Topic::kAdmin, &sleigh_Request_desc}};
  for (const auto& [t, desc] : topics) {
    const dds_entity_t topic = MakeTopic(t, desc);
    const dds_entity_t w = MakeWriter(t, topic);
    MakeReader(t, topic);
    EXPECT_TRUE(WaitFor([&] { return Matched(w, 1); })) << TopicName(t);
  }
}

// What the simulation thread writes every tick for every instance is best-effort on both sides:
// a reliable writer blocks (up to max_blocking) when a reader stops acknowledging, and the whole
// fleet would wait for it. (sleigh/controller was reliable.)
TEST(Qos, PerTickTopicsAreBestEffort) {
  for (Topic t : {Topic::kState, Topic::kClock, Topic::kController}) {
    for (Endpoint e : {Endpoint::kReader, Endpoint::kWriter}) {
      const QosPtr q = MakeQos(t, e);
      dds_reliability_kind_t kind{};
      dds_duration_t blocking = 0;
      ASSERT_TRUE(dds_qget_reliability(q.get(), &kind, &blocking)) << TopicName(t);
      EXPECT_EQ(kind, DDS_RELIABILITY_BEST_EFFORT) << TopicName(t);
      dds_history_kind_t history{};
      int32_t depth = 0;
      ASSERT_TRUE(dds_qget_history(q.get(), &history, &depth)) << TopicName(t);
      EXPECT_EQ(history, DDS_HISTORY_KEEP_LAST) << TopicName(t);
      EXPECT_EQ(depth, 1) << TopicName(t);
    }
  }
}

TEST_F(WireTest, StateRoundTripsWithItsSequences) {
  const dds_entity_t topic = MakeTopic(Topic::kState, &sleigh_State_desc);
  const dds_entity_t w = MakeWriter(Topic::kState, topic);
  const dds_entity_t r = MakeReader(Topic::kState, topic);
  ASSERT_TRUE(WaitFor([&] { return Matched(w, 1); }));
  double shape[2] = {0.5, -0.25};
  double velocity[3] = {1.0, 2.0, 3.0};
  sleigh_State s{};
  std::strcpy(s.id, "rotor-1");
  s.seq = 42;
  s.t = 0.42;
  s.theta = 7.0;
  s.shape = {2, 2, shape, false};
  s.velocity = {3, 3, velocity, false};
  s.mode = sleigh_MODE_EXTERNAL;
  ASSERT_EQ(dds_write(w, &s), DDS_RETCODE_OK);
  void* buf[1] = {nullptr};
  dds_sample_info_t si[1];
  int n = 0;
  ASSERT_TRUE(WaitFor([&] { return (n = dds_take(r, buf, si, 1, 1)) > 0; }));
  const auto* got = static_cast<const sleigh_State*>(buf[0]);
  EXPECT_STREQ(got->id, "rotor-1");
  EXPECT_EQ(got->seq, 42u);
  EXPECT_EQ(got->theta, 7.0);
  ASSERT_EQ(got->shape._length, 2u);
  EXPECT_EQ(got->shape._buffer[1], -0.25);
  ASSERT_EQ(got->velocity._length, 3u);
  EXPECT_EQ(got->velocity._buffer[2], 3.0);
  EXPECT_EQ(got->mode, sleigh_MODE_EXTERNAL);
  dds_return_loan(r, buf, n);
}

// A reader that joins late sees the instances that are alive, not the disposed one.
TEST_F(WireTest, LateJoinerSeesTheFleetAsItIs) {
  const dds_entity_t topic = MakeTopic(Topic::kInstances, &sleigh_InstanceInfo_desc);
  const dds_entity_t w = MakeWriter(Topic::kInstances, topic);
  for (const char* id : {"a", "b", "c"}) {
    sleigh_InstanceInfo info{};
    std::strcpy(info.id, id);
    std::strcpy(info.model, "viscous");
    ASSERT_EQ(dds_write(w, &info), DDS_RETCODE_OK);
    info.mode = sleigh_MODE_EXTERNAL;  // a second sample per instance: depth 1 keeps only this one
    ASSERT_EQ(dds_write(w, &info), DDS_RETCODE_OK);
  }
  sleigh_InstanceInfo killed{};
  std::strcpy(killed.id, "b");
  ASSERT_EQ(dds_dispose(w, &killed), DDS_RETCODE_OK);

  const dds_entity_t r = MakeReader(Topic::kInstances, topic);
  std::vector<std::string> alive;
  WaitFor([&] {
    void* buf[8] = {nullptr};
    dds_sample_info_t si[8];
    const int n = dds_take(r, buf, si, 8, 8);
    for (int i = 0; i < n; ++i) {
      const auto* info = static_cast<const sleigh_InstanceInfo*>(buf[i]);
      if (si[i].valid_data) {
        alive.push_back(info->id);
        EXPECT_EQ(info->mode, sleigh_MODE_EXTERNAL) << info->id;
      }
    }
    if (n > 0) dds_return_loan(r, buf, n);
    return alive.size() >= 2;
  });
  std::this_thread::sleep_for(100ms);  // anything else would have arrived with the others
  void* buf[8] = {nullptr};
  dds_sample_info_t si[8];
  const int extra = dds_take(r, buf, si, 8, 8);
  for (int i = 0; i < extra; ++i)
    if (si[i].valid_data) alive.push_back(static_cast<const sleigh_InstanceInfo*>(buf[i])->id);
  if (extra > 0) dds_return_loan(r, buf, extra);
  std::sort(alive.begin(), alive.end());
  EXPECT_EQ(alive, (std::vector<std::string>{"a", "c"}));
}

TEST_F(WireTest, LateJoinerGetsTheLastEventHistory) {
  const dds_entity_t topic = MakeTopic(Topic::kEvents, &sleigh_Event_desc);
  const dds_entity_t w = MakeWriter(Topic::kEvents, topic);
  const int written = kEventHistory + 6;
  for (int i = 1; i <= written; ++i) {
    sleigh_Event e{};
    std::strcpy(e.server, "s");
    e.seq = static_cast<uint64_t>(i);
    ASSERT_EQ(dds_write(w, &e), DDS_RETCODE_OK);
  }
  const dds_entity_t r = MakeReader(Topic::kEvents, topic);
  std::vector<uint64_t> seqs;
  WaitFor([&] {
    void* buf[16] = {nullptr};
    dds_sample_info_t si[16];
    const int n = dds_take(r, buf, si, 16, 16);
    for (int i = 0; i < n; ++i)
      if (si[i].valid_data) seqs.push_back(static_cast<const sleigh_Event*>(buf[i])->seq);
    if (n > 0) dds_return_loan(r, buf, n);
    return seqs.size() >= static_cast<size_t>(kEventHistory);
  });
  ASSERT_EQ(seqs.size(), static_cast<size_t>(kEventHistory));
  EXPECT_EQ(seqs.front(), static_cast<uint64_t>(written - kEventHistory + 1));
  EXPECT_EQ(seqs.back(), static_cast<uint64_t>(written));
}

// The Security element names every file of the identity directory as a file: URI (the CRL only
// when there is one), and a directory without one of the required files is refused by name.
TEST(SecurityConfig, NamesEveryFileAndRefusesAMissingOne) {
  char tmpl[] = "/tmp/sleigh-security-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  for (const char* f : {"ca.pem", "cert.pem", "key.pem", "governance.p7s", "permissions.p7s"})
    std::ofstream(dir + "/" + f) << "x";
  const std::string xml = SecurityConfigXml(SecurityFilesIn(dir));
  EXPECT_NE(xml.find("<IdentityCA>file:" + dir + "/ca.pem</IdentityCA>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<PermissionsCA>file:" + dir + "/ca.pem</PermissionsCA>"), std::string::npos);
  EXPECT_NE(xml.find("<PrivateKey>file:" + dir + "/key.pem</PrivateKey>"), std::string::npos);
  EXPECT_NE(xml.find("<Permissions>file:" + dir + "/permissions.p7s</Permissions>"),
            std::string::npos);
  EXPECT_EQ(xml.find("<CRL>"), std::string::npos);
  std::ofstream(dir + "/crl.pem") << "x";
  EXPECT_NE(SecurityConfigXml(SecurityFilesIn(dir)).find("<CRL>file:" + dir + "/crl.pem</CRL>"),
            std::string::npos);
  std::remove((dir + "/key.pem").c_str());
  try {
    SecurityFilesIn(dir);
    ADD_FAILURE() << "no error without key.pem";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("key.pem"), std::string::npos) << e.what();
  }
  for (const char* f : {"ca.pem", "cert.pem", "governance.p7s", "permissions.p7s", "crl.pem"})
    std::remove((dir + "/" + f).c_str());
  rmdir(dir.c_str());
}

// Spawn, kill and world control on sleigh/admin, the rest on sleigh/request: the line between the
// operator and the admin role (security/README.md).
TEST(RequestTopic, FleetAndWorldControlGoOnTheAdminTopic) {
  using protocol::Op;
  for (int i = 1; i < protocol::kOpCount; ++i) {
    const auto op = static_cast<Op>(i);
    const bool admin = op == Op::kSpawn || op == Op::kKill || op == Op::kPause ||
                       op == Op::kResume || op == Op::kStep || op == Op::kSetRate;
    EXPECT_EQ(RequestTopic(op), admin ? Topic::kAdmin : Topic::kRequest) << protocol::ToString(op);
  }
}

// A request with more parameters than the IDL bound never leaves the client.
TEST_F(WireTest, BoundsAreEnforcedAtTheWriter) {
  const dds_entity_t topic = MakeTopic(Topic::kRequest, &sleigh_Request_desc);
  const dds_entity_t w = MakeWriter(Topic::kRequest, topic);
  std::vector<sleigh_NamedValue> values(33);
  for (auto& v : values) std::strcpy(v.name, "m");
  sleigh_Request req{};
  req.body._d = sleigh_OP_SPAWN;
  req.body._u.spawn.params = {33, 33, values.data(), false};
  EXPECT_EQ(dds_write(w, &req), DDS_RETCODE_BAD_PARAMETER);
  req.body._u.spawn.params = {32, 32, values.data(), false};
  EXPECT_EQ(dds_write(w, &req), DDS_RETCODE_OK);
}

}  // namespace
}  // namespace sleigh::wire
