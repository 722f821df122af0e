// Several servers, one fleet, from one server's core: ids stay unique across servers (a spawn of
// another server's id is refused, generated ids skip them), a spawn race is settled by the names
// alone, and another server's torque and goal samples are ignored without an event.
#include <gtest/gtest.h>

#include "fake_transport.h"
#include "sleigh/server/world.h"

namespace sleigh::server {
namespace {

using testing::FakeTransport;

InstanceSpec Spec(const std::string& id, const std::string& model = "viscous") {
  InstanceSpec s;
  s.id = id;
  s.model = model;
  return s;
}

class WorldServersTest : public ::testing::Test {
 protected:
  WorldServersTest() : config_(Named("b")), world_(config_, transport_) {}
  static ServerConfig Named(const std::string& name) {
    ServerConfig c;
    c.name = name;
    return c;
  }
  protocol::Reply Request(FleetCommand command) {
    RequestOrigin origin;
    origin.seq = ++seq_;
    world_.Handle(std::move(command), origin, 0.0);
    EXPECT_FALSE(transport_.replies.empty());
    return transport_.replies.back().data;
  }
  // What the transport posts for another server's catalogue entry (server "" = gone).
  void Entry(const std::string& id, const std::string& server) {
    world_.Handle(CatalogueEntry{id, server}, std::nullopt, 0.0);
  }

  ServerConfig config_;
  FakeTransport transport_;
  World world_;
  uint64_t seq_ = 0;
};

TEST_F(WorldServersTest, AnIdOnAnotherServerIsRefusedNamingThatServer) {
  Entry("v1", "a");
  const size_t events = transport_.events.size();
  const protocol::Reply r = Request(SpawnCommand{Spec("v1")});
  EXPECT_EQ(r.code, ErrorCode::kDuplicateId);
  EXPECT_NE(r.message.find("server 'a'"), std::string::npos) << r.message;
  EXPECT_EQ(world_.fleet().size(), 0u);
  EXPECT_TRUE(transport_.catalogue.empty());
  EXPECT_EQ(transport_.events.size(), events + 1);  // the rejection, nothing else
  // Once it left the other server (killed, or that server's lease lapsed) the id is free.
  Entry("v1", "");
  EXPECT_TRUE(Request(SpawnCommand{Spec("v1")}).ok());
}

TEST_F(WorldServersTest, GeneratedIdsSkipTheOtherServersIds) {
  Entry("viscous-1", "a");
  Entry("viscous-3", "c");
  EXPECT_EQ(Request(SpawnCommand{Spec("")}).id, "viscous-2");
  EXPECT_EQ(Request(SpawnCommand{Spec("")}).id, "viscous-4");
}

// A race: "b" and another server spawned the same id before either saw the other's entry.
TEST_F(WorldServersTest, ARaceIsLostByTheNameThatSortsLater) {
  ASSERT_TRUE(Request(SpawnCommand{Spec("x")}).ok());
  ASSERT_TRUE(Request(SpawnCommand{Spec("y")}).ok());
  const size_t publishes = transport_.instance_publishes;
  Entry("x", "c");  // "b" < "c": b keeps x and restates its entry
  EXPECT_NE(world_.fleet().Find("x"), nullptr);
  EXPECT_EQ(transport_.instance_publishes, publishes + 1);
  EXPECT_TRUE(transport_.withdrawn.empty());
  Entry("y", "a");  // "a" < "b": b gives y up, without disposing a's entry, and says so
  EXPECT_EQ(world_.fleet().Find("y"), nullptr);
  EXPECT_EQ(transport_.withdrawn, std::vector<std::string>{"y"});
  EXPECT_TRUE(transport_.removed.empty());
  const auto killed = transport_.EventsOf(EventKind::kKilled);
  ASSERT_EQ(killed.size(), 1u);
  EXPECT_EQ(killed[0].id, "y");
  EXPECT_EQ(killed[0].code, ErrorCode::kDuplicateId);
  EXPECT_NE(killed[0].text.find("'a'"), std::string::npos) << killed[0].text;
  // The other instance is untouched.
  EXPECT_NE(world_.fleet().Find("x"), nullptr);
}

// Issue 11, defect 4: after `kill -STOP` of one server for 2.5 s (past its catalogue lease)
// another server spawned the same id, and the stalled server, name sorting later, killed its own
// long-running instance ("also spawned at the same moment"). The instance that existed before
// the other spawn keeps the id, whatever the names; within a second the names decide as before.
TEST_F(WorldServersTest, AnInstanceThatExistedBeforeTheOtherSpawnIsNeverRemoved) {
  world_.SetUtcAtZero(1000.0);
  ASSERT_TRUE(Request(SpawnCommand{Spec("old")}).ok());  // at UTC 1000
  EXPECT_EQ(transport_.catalogue["old"].spawned_utc, 1000.0);
  ASSERT_TRUE(Request(SpawnCommand{Spec("racy")}).ok());
  ASSERT_TRUE(Request(SpawnCommand{Spec("young")}).ok());
  world_.Handle(CatalogueEntry{"old", "a", 1060.0}, std::nullopt,
                60.0);  // "a" < "b", spawned 60 s later
  EXPECT_NE(world_.fleet().Find("old"), nullptr);
  EXPECT_TRUE(transport_.withdrawn.empty());
  world_.Handle(CatalogueEntry{"racy", "a", 1000.5}, std::nullopt, 60.0);  // a true race: the names
  EXPECT_EQ(world_.fleet().Find("racy"), nullptr);
  world_.Handle(CatalogueEntry{"young", "c", 900.0}, std::nullopt, 60.0);  // "c" > "b", but older
  EXPECT_EQ(world_.fleet().Find("young"), nullptr);
  EXPECT_EQ(transport_.withdrawn, (std::vector<std::string>{"racy", "young"}));
  const auto killed = transport_.EventsOf(EventKind::kKilled);
  ASSERT_EQ(killed.size(), 2u);
  EXPECT_NE(killed[1].text.find("has held it since"), std::string::npos) << killed[1].text;
}

TEST_F(WorldServersTest, TheOtherServersTorqueAndGoalSamplesAreIgnoredSilently) {
  ASSERT_TRUE(Request(SpawnCommand{Spec("mine")}).ok());
  Entry("theirs", "a");
  const size_t events = transport_.events.size();
  world_.Handle(TorqueCommand{"theirs", 0.5, TorqueSource::kTopic}, std::nullopt, 0.0);
  world_.Handle(GoalCommand{"theirs", control::NoGoal{}}, std::nullopt, 0.0);
  world_.Handle(TorqueWriterLost{"theirs"}, std::nullopt, 0.0);
  EXPECT_EQ(transport_.events.size(), events);
  // An id no server holds is still rejected with an event, and a request still gets its reply.
  world_.Handle(TorqueCommand{"nobody", 0.5, TorqueSource::kTopic}, std::nullopt, 0.0);
  EXPECT_EQ(transport_.events.size(), events + 1);
  EXPECT_EQ(Request(TorqueCommand{"theirs", 0.5, TorqueSource::kRequest}).code,
            ErrorCode::kUnknownInstance);
}

}  // namespace
}  // namespace sleigh::server
