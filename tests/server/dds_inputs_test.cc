// sleighd's DDS input thread on real DDS (loopback, one process): a sample whose handling throws
// turns into a typed error and the thread reads on; a registered controller's torque writer that
// lapses before writing anything loses that instance its writer; a waitset that fails is
// reported, not left as a deaf server.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "dds_test_env.h"
#include "sleigh.h"
#include "sleigh/server/dds/dds_inputs.h"
#include "sleigh/wire/participant.h"
#include "sleigh/wire/topics.h"

namespace sleigh::server::dds {
namespace {

using namespace std::chrono_literals;

// What the input thread posted, for the test thread.
struct Posted {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<Envelope> envelopes;
  bool WaitFor(size_t n, std::chrono::milliseconds limit) {
    std::unique_lock<std::mutex> lock(mu);
    return cv.wait_for(lock, limit, [&] { return envelopes.size() >= n; });
  }
};

dds_entity_t RequestWriter(dds_entity_t pp, wire::Topic t = wire::Topic::kRequest) {
  auto tq = wire::MakeQos(t, wire::Endpoint::kTopic);
  const dds_entity_t topic =
      dds_create_topic(pp, &sleigh_Request_desc, wire::TopicName(t), tq.get(), nullptr);
  auto wq = wire::MakeQos(t, wire::Endpoint::kWriter);
  return dds_create_writer(pp, topic, wq.get(), nullptr);
}

// A torque writer as the client library makes one (MANUAL_BY_TOPIC, `lease` seconds).
dds_entity_t TorqueWriter(dds_entity_t pp, double lease) {
  auto tq = wire::MakeQos(wire::Topic::kTorque, wire::Endpoint::kTopic);
  const dds_entity_t topic = dds_create_topic(
      pp, &sleigh_TorqueCommand_desc, wire::TopicName(wire::Topic::kTorque), tq.get(), nullptr);
  auto wq = wire::MakeQos(wire::Topic::kTorque, wire::Endpoint::kWriter, lease);
  return dds_create_writer(pp, topic, wq.get(), nullptr);
}

bool Matched(dds_entity_t writer) {
  dds_publication_matched_status_t st{};
  return dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK && st.current_count > 0;
}

// The first request makes the core's Post throw (as an allocation failure would): it becomes an
// INTERNAL error for that request's origin, and the next request still arrives. Before, the
// exception left the input thread and ended the process (std::terminate), with the loan out.
TEST(DdsInputs, AnExceptionForOneSampleBecomesATypedErrorAndReadingGoesOn) {
  wire::Participant participant(sleigh::testing::TestDomain());
  Posted posted;
  std::atomic<int> calls{0};
  DdsInputs inputs(participant.handle(), "sleighd", [&](Envelope e) {
    if (calls++ == 0) throw std::runtime_error("no memory for this one");
    std::lock_guard<std::mutex> lock(posted.mu);
    posted.envelopes.push_back(std::move(e));
    posted.cv.notify_all();
  });
  inputs.Start();
  const dds_entity_t writer = RequestWriter(participant.handle());
  ASSERT_GT(writer, 0);
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (!Matched(writer) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(5ms);
  for (uint64_t seq : {1u, 2u}) {
    sleigh_Request r{};
    r.seq = seq;
    r.body._d = sleigh_OP_LIST;
    ASSERT_EQ(dds_write(writer, &r), DDS_RETCODE_OK);
  }
  ASSERT_TRUE(posted.WaitFor(2, 5s));
  std::lock_guard<std::mutex> lock(posted.mu);
  const auto* notice = std::get_if<Notice>(&posted.envelopes[0].command);
  ASSERT_NE(notice, nullptr);
  const auto* error = std::get_if<InvalidCommand>(notice);
  ASSERT_NE(error, nullptr);
  EXPECT_EQ(error->code, ErrorCode::kInternal);
  EXPECT_NE(error->message.find("no memory for this one"), std::string::npos) << error->message;
  ASSERT_TRUE(posted.envelopes[0].origin);
  EXPECT_EQ(posted.envelopes[0].origin->seq, 1u);  // replied to the request that failed
  const auto* fleet = std::get_if<FleetCommand>(&posted.envelopes[1].command);
  ASSERT_NE(fleet, nullptr);
  EXPECT_TRUE(std::holds_alternative<ListCommand>(*fleet));
  EXPECT_EQ(posted.envelopes[1].origin->seq, 2u);
}

// A lockstep controller registers and never answers (killed before its first answer): its
// torque writer wrote nothing, so no instance ties it to "b"; its participant, which sent the
// registration, does. When the writer's lease lapses, b loses its torque writer. Before, the
// lapse named a writer nobody knew and nothing was posted.
TEST(DdsInputs, ARegisteredInstanceWhoseWriterNeverWroteLosesItAtTheLease) {
  wire::Participant server(sleigh::testing::TestDomain());
  Posted posted;
  DdsInputs inputs(server.handle(), "sleighd", [&](Envelope e) {
    std::lock_guard<std::mutex> lock(posted.mu);
    posted.envelopes.push_back(std::move(e));
    posted.cv.notify_all();
  });
  inputs.Start();
  const dds_entity_t controller = dds_create_participant(
      static_cast<dds_domainid_t>(sleigh::testing::TestDomain()), nullptr, nullptr);
  ASSERT_GT(controller, 0);
  const dds_entity_t requests = RequestWriter(controller);
  const dds_entity_t torque = TorqueWriter(controller, 0.3);
  ASSERT_GT(requests, 0);
  ASSERT_GT(torque, 0);
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (!(Matched(requests) && Matched(torque)) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(5ms);
  sleigh_Request r{};
  r.seq = 1;
  r.body._d = sleigh_OP_REGISTER_CONTROLLER;
  std::strcpy(r.body._u.register_controller, "b");
  ASSERT_EQ(dds_write(requests, &r), DDS_RETCODE_OK);
  ASSERT_TRUE(posted.WaitFor(2, 5s));  // the registration, then the loss
  {
    std::lock_guard<std::mutex> lock(posted.mu);
    const auto* first = std::get_if<FleetCommand>(&posted.envelopes[0].command);
    ASSERT_NE(first, nullptr);
    EXPECT_TRUE(std::holds_alternative<RegisterControllerCommand>(*first));
    const auto* second = std::get_if<FleetCommand>(&posted.envelopes[1].command);
    ASSERT_NE(second, nullptr);
    const auto* lost = std::get_if<TorqueWriterLost>(second);
    ASSERT_NE(lost, nullptr);
    EXPECT_EQ(lost->id, "b");
  }
  dds_delete(controller);
}

// The request topics are the role boundary (wire::RequestTopic): a spawn on sleigh/request is
// refused with BAD_REQUEST (an operator, who may write there, cannot spawn), a spawn on
// sleigh/admin and a LIST on either go through.
TEST(DdsInputs, AnAdminRequestIsTakenOnlyFromTheAdminTopic) {
  wire::Participant participant(sleigh::testing::TestDomain());
  Posted posted;
  DdsInputs inputs(participant.handle(), "sleighd", [&](Envelope e) {
    std::lock_guard<std::mutex> lock(posted.mu);
    posted.envelopes.push_back(std::move(e));
    posted.cv.notify_all();
  });
  inputs.Start();
  const dds_entity_t instance_writer = RequestWriter(participant.handle(), wire::Topic::kRequest);
  const dds_entity_t admin_writer = RequestWriter(participant.handle(), wire::Topic::kAdmin);
  ASSERT_GT(instance_writer, 0);
  ASSERT_GT(admin_writer, 0);
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (!(Matched(instance_writer) && Matched(admin_writer)) &&
         std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(5ms);
  auto write = [](dds_entity_t w, uint64_t seq, sleigh_Op op) {
    sleigh_Request r{};
    r.seq = seq;
    r.body._d = op;
    if (op == sleigh_OP_SPAWN) std::strcpy(r.body._u.spawn.model, "viscous");
    ASSERT_EQ(dds_write(w, &r), DDS_RETCODE_OK);
  };
  write(instance_writer, 1, sleigh_OP_SPAWN);
  ASSERT_TRUE(posted.WaitFor(1, 5s));
  write(admin_writer, 2, sleigh_OP_SPAWN);
  ASSERT_TRUE(posted.WaitFor(2, 5s));
  write(admin_writer, 3, sleigh_OP_LIST);
  ASSERT_TRUE(posted.WaitFor(3, 5s));
  std::lock_guard<std::mutex> lock(posted.mu);
  ASSERT_EQ(posted.envelopes.size(), 3u);
  const auto* notice = std::get_if<Notice>(&posted.envelopes[0].command);
  ASSERT_NE(notice, nullptr);
  const auto* error = std::get_if<InvalidCommand>(notice);
  ASSERT_NE(error, nullptr);
  EXPECT_EQ(error->code, ErrorCode::kBadRequest);
  EXPECT_NE(error->message.find("sleigh/admin"), std::string::npos) << error->message;
  EXPECT_EQ(posted.envelopes[0].origin->seq, 1u);
  const auto* spawn = std::get_if<FleetCommand>(&posted.envelopes[1].command);
  ASSERT_NE(spawn, nullptr);
  EXPECT_TRUE(std::holds_alternative<SpawnCommand>(*spawn));
  const auto* list = std::get_if<FleetCommand>(&posted.envelopes[2].command);
  ASSERT_NE(list, nullptr);
  EXPECT_TRUE(std::holds_alternative<ListCommand>(*list));
}

// The waitset goes away under the input thread (here: its participant is deleted): the thread
// reports it through `fatal` and ends. Before, it logged and ended silently, and sleighd went on
// stepping without reading another command.
TEST(DdsInputs, AFailedWaitsetIsReported) {
  const dds_entity_t pp = dds_create_participant(
      static_cast<dds_domainid_t>(sleigh::testing::TestDomain()), nullptr, nullptr);
  ASSERT_GT(pp, 0);
  std::mutex mu;
  std::condition_variable cv;
  std::string reason;
  DdsInputs inputs(
      pp, "sleighd", [](Envelope) {},
      [&](const std::string& why) {
        std::lock_guard<std::mutex> lock(mu);
        reason = why;
        cv.notify_all();
      });
  inputs.Start();
  std::this_thread::sleep_for(50ms);
  dds_delete(pp);
  std::unique_lock<std::mutex> lock(mu);
  ASSERT_TRUE(cv.wait_for(lock, 5s, [&] { return !reason.empty(); }));
  EXPECT_EQ(reason.rfind("input waitset failed: ", 0), 0u) << reason;
}

}  // namespace
}  // namespace sleigh::server::dds
