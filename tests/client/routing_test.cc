// The routing rules of several servers (client/lib/routing.h), as pure functions: which server
// a request goes to, what the client must look at before it can tell, and the refusals. The
// same rules on real DDS: tests/client/client_test.cc (TwoServers) and
// tests/e2e/multi_server_test.cc.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "routing.h"

namespace sleigh::client::routing {
namespace {

using namespace std::chrono_literals;

InstanceInfo Entry(const std::string& id, const std::string& server) {
  InstanceInfo i;
  i.id = id;
  i.model = "viscous";
  i.server = server;
  return i;
}

ServerInfo Server(const std::string& name, uint32_t instances = 0, uint32_t capacity = 100,
                  double load = 0.0) {
  ServerInfo s;
  s.name = name;
  s.instances = instances;
  s.capacity = capacity;
  s.load = load;
  return s;
}

Servers Of(std::initializer_list<ServerInfo> list) {
  Servers out;
  for (const auto& s : list) out[s.name] = s;
  return out;
}

// Everything the client could look at: a View with every snapshot filled in.
View World(Fleet fleet, Servers servers, Lists lists = {}) {
  View w;
  w.domain = 7;
  w.fleet = std::move(fleet);
  w.servers = std::move(servers);
  w.lists = std::move(lists);
  return w;
}

// A rule followed as the client follows it (Client::Impl::Route): each snapshot it asks for is
// filled in from `world`. The outcome is the server, or the refusal's what(); `asked` lists the
// snapshots in the order the rule asked for them.
struct Routed {
  std::string outcome;
  std::string asked;
};
template <class Rule>
Routed Follow(const Rule& rule, const View& world) {
  View view;
  view.domain = world.domain;
  view.only_server = world.only_server;
  Routed run;
  for (int i = 0; i < 4; ++i) {
    const Decision d = rule(view);
    if (const auto* server = std::get_if<std::string>(&d)) {
      run.outcome = *server;
      return run;
    }
    if (const auto* refusal = std::get_if<RequestError>(&d)) {
      run.outcome = refusal->what();
      return run;
    }
    run.asked += run.asked.empty() ? "" : ", ";
    switch (std::get<Need>(d)) {
      case Need::kFleet:
        run.asked += "fleet";
        view.fleet = world.fleet;
        break;
      case Need::kServers:
        run.asked += "servers";
        view.servers = world.servers;
        break;
      case Need::kLists:
        run.asked += "lists";
        view.lists = world.lists;
        break;
    }
  }
  run.outcome = "asked for a snapshot twice";
  return run;
}

Routed Instance(const std::string& id, const View& world) {
  return Follow([&](const View& v) { return InstanceTarget(id, v); }, world);
}
Routed SpawnOn(const std::string& named, const View& world) {
  return Follow([&](const View& v) { return SpawnTarget(named, v); }, world);
}
Routed WorldControl(const std::string& named, const View& world) {
  return Follow([&](const View& v) { return WorldTarget(named, v); }, world);
}

// --- a request about an instance -------------------------------------------------------------

TEST(InstanceTarget, ClientOptionsServerGoesThereAskingNothing) {
  View w = World({{{"x", Entry("x", "b")}}, {}}, Of({Server("a"), Server("b")}));
  w.only_server = "a";
  const Routed r = Instance("x", w);
  EXPECT_EQ(r.outcome, "a");
  EXPECT_EQ(r.asked, "");
}

TEST(InstanceTarget, TheCatalogueEntryBeatsAnOwnSpawnAndNeedsNoServers) {
  // This client spawned "x" on b, but the catalogue (the servers' own word) has it on a.
  const Fleet fleet{{{"x", Entry("x", "a")}}, {{"x", {"b", 100ms}}}};
  const Routed r = Instance("x", World(fleet, Of({Server("a"), Server("b")})));
  EXPECT_EQ(r.outcome, "a");
  EXPECT_EQ(r.asked, "fleet");  // no wait for a settled view of the servers
}

TEST(InstanceTarget, AnOwnSpawnOfAnyAgeWhenTheCatalogueLacksIt) {
  // The 2 s of kUnseenSpawn bound only the counting for placement, not where the instance is.
  const Routed r = Instance("x", World({{}, {{"x", {"b", 30s}}}}, Of({Server("a"), Server("b")})));
  EXPECT_EQ(r.outcome, "b");
  EXPECT_EQ(r.asked, "fleet");
}

TEST(InstanceTarget, UnknownToTheClientTheOnlyServerWithoutAList) {
  const Routed r =
      Instance("x", World({{{"y", Entry("y", "a")}}, {{"z", {"a", 0ms}}}}, Of({Server("a")})));
  EXPECT_EQ(r.outcome, "a");
  EXPECT_EQ(r.asked, "fleet, servers");
}

TEST(InstanceTarget, UnknownToTheClientWithSeveralServersTheOneWhoseListHasIt) {
  const Lists lists{{"a", {"a1", "a2"}}, {"b", {"x"}}, {"c", {}}};
  const Routed r = Instance("x", World({}, Of({Server("a"), Server("b"), Server("c")}), lists));
  EXPECT_EQ(r.outcome, "b");
  EXPECT_EQ(r.asked, "fleet, servers, lists");
}

TEST(InstanceTarget, InNoListUnknownInstanceNamingTheServers) {
  const Lists lists{{"a", {"a1"}}, {"b", {}}};
  const Routed r = Instance("x", World({}, Of({Server("b"), Server("a")}), lists));
  EXPECT_EQ(r.outcome, "UNKNOWN_INSTANCE: id: no instance 'x' on any of the 2 servers (a, b)");
  const Decision d = InstanceTarget("x", World({}, Of({Server("b"), Server("a")}), lists));
  ASSERT_TRUE(std::holds_alternative<RequestError>(d));
  EXPECT_EQ(std::get<RequestError>(d).code(), ErrorCode::kUnknownInstance);
}

// --- a spawn ---------------------------------------------------------------------------------

TEST(SpawnTarget, TheNamedServerAskingNothing) {
  const Routed r = SpawnOn("b", World({}, Of({Server("a"), Server("b", 50)})));
  EXPECT_EQ(r.outcome, "b");
  EXPECT_EQ(r.asked, "");
}

TEST(SpawnTarget, ANameOtherThanClientOptionsServerIsABadRequest) {
  View w = World({}, Of({Server("a"), Server("b")}));
  w.only_server = "a";
  EXPECT_EQ(SpawnOn("b", w).outcome,
            "BAD_REQUEST: server: this client talks to 'a' only, not to 'b'");
  EXPECT_EQ(SpawnOn("a", w).outcome, "a");
  const Routed unnamed = SpawnOn("", w);
  EXPECT_EQ(unnamed.outcome, "a");
  EXPECT_EQ(unnamed.asked, "");
}

TEST(SpawnTarget, LeastLoadedReadsTheServersThenTheFleet) {
  // The catalogue is read once the view has settled, so that it is as fresh as the servers.
  const Routed r =
      SpawnOn("", World({{{"a1", Entry("a1", "a")}}, {}}, Of({Server("a"), Server("b")})));
  EXPECT_EQ(r.outcome, "b");
  EXPECT_EQ(r.asked, "servers, fleet");
}

TEST(SpawnTarget, CountsTheCatalogue) {
  const Catalogue cat{{"a1", Entry("a1", "a")}, {"a2", Entry("a2", "a")}, {"b1", Entry("b1", "b")}};
  EXPECT_EQ(SpawnOn("", World({cat, {}}, Of({Server("a"), Server("b")}))).outcome, "b");
}

TEST(SpawnTarget, CountsOwnSpawnsNotInTheCatalogueWhileYoungerThanTwoSeconds) {
  const Catalogue cat{{"a1", Entry("a1", "a")}, {"a2", Entry("a2", "a")}, {"b1", Entry("b1", "b")}};
  // Two fresh spawns on b whose entries have not come yet: b holds 3 against a's 2.
  const OwnSpawns young{{"b2", {"b", 100ms}}, {"b3", {"b", 1900ms}}};
  EXPECT_EQ(SpawnOn("", World({cat, young}, Of({Server("a"), Server("b")}))).outcome, "a");
  // Older than kUnseenSpawn (killed before their entries ever came): they no longer count.
  const OwnSpawns old{{"b2", {"b", 2s}}, {"b3", {"b", 5s}}};
  EXPECT_EQ(SpawnOn("", World({cat, old}, Of({Server("a"), Server("b")}))).outcome, "b");
}

TEST(SpawnTarget, AnOwnSpawnWhoseEntryIsInIsCountedOnce) {
  const Catalogue cat{{"a1", Entry("a1", "a")}, {"b1", Entry("b1", "b")}, {"b2", Entry("b2", "b")}};
  const OwnSpawns mine{{"b1", {"b", 10ms}}, {"b2", {"b", 10ms}}};
  const auto loads = SpawnLoads({cat, mine}, Of({Server("a"), Server("b")}));
  ASSERT_EQ(loads.size(), 2u);
  EXPECT_EQ(loads[0].name, "a");
  EXPECT_EQ(loads[0].instances, 1u);
  EXPECT_EQ(loads[1].name, "b");
  EXPECT_EQ(loads[1].instances, 2u);
}

TEST(SpawnTarget, AtLeastServerInfosCount) {
  // A process that has just started holds only part of a's catalogue; a's ServerInfo says 5.
  const Catalogue cat{{"a1", Entry("a1", "a")}, {"b1", Entry("b1", "b")}, {"b2", Entry("b2", "b")}};
  const Servers servers = Of({Server("a", 5, 100, 0.1), Server("b", 0, 100, 0.9)});
  EXPECT_EQ(SpawnOn("", World({cat, {}}, servers)).outcome, "b");
  const auto loads = SpawnLoads({cat, {}}, servers);
  ASSERT_EQ(loads.size(), 2u);
  EXPECT_EQ(loads[0].instances, 5u);  // max(1 in the catalogue, 5 announced)
  EXPECT_EQ(loads[0].capacity, 100u);
  EXPECT_EQ(loads[0].load, 0.1);
  EXPECT_EQ(loads[1].instances, 2u);  // max(2 in the catalogue, 0 announced)
}

TEST(SpawnTarget, ThenPlacementsOrderOnTheCounts) {
  // Equal counts for equal capacity: the lower load, then the name (placement.h).
  EXPECT_EQ(SpawnOn("", World({}, Of({Server("a", 1, 10, 0.5), Server("b", 1, 10, 0.2)}))).outcome,
            "b");
  EXPECT_EQ(SpawnOn("", World({}, Of({Server("b", 1, 10, 0.2), Server("a", 1, 10, 0.2)}))).outcome,
            "a");
  // A server unknown to the catalogue still counts: it is one of the servers.
  const Catalogue cat{{"a1", Entry("a1", "a")}};
  EXPECT_EQ(SpawnOn("", World({cat, {}}, Of({Server("a"), Server("c")}))).outcome, "c");
}

// --- world control ---------------------------------------------------------------------------

TEST(WorldTarget, TheNamedServerAskingNothing) {
  const Routed r = WorldControl("b", World({}, Of({Server("a"), Server("b")})));
  EXPECT_EQ(r.outcome, "b");
  EXPECT_EQ(r.asked, "");
}

TEST(WorldTarget, ClientOptionsServerAskingNothing) {
  View w = World({}, Of({Server("a"), Server("b")}));
  w.only_server = "b";
  const Routed r = WorldControl("", w);
  EXPECT_EQ(r.outcome, "b");
  EXPECT_EQ(r.asked, "");
}

TEST(WorldTarget, TheOnlyServer) {
  const Routed r = WorldControl("", World({}, Of({Server("solo")})));
  EXPECT_EQ(r.outcome, "solo");
  EXPECT_EQ(r.asked, "servers");
}

TEST(WorldTarget, SeveralServersAndNoNameIsABadRequestNamingThem) {
  const Routed r = WorldControl("", World({}, Of({Server("beta"), Server("alpha")})));
  EXPECT_EQ(
      r.outcome,
      "BAD_REQUEST: world control needs a server name: 2 servers on DDS domain 7 (alpha, beta)");
  EXPECT_EQ(r.asked, "servers");  // the fleet plays no part
  const Decision d = WorldTarget("", World({}, Of({Server("beta"), Server("alpha")})));
  ASSERT_TRUE(std::holds_alternative<RequestError>(d));
  EXPECT_EQ(std::get<RequestError>(d).code(), ErrorCode::kBadRequest);
}

// --- the settled view ------------------------------------------------------------------------

TEST(Settled, NotBeforeThreeTenthsOfASecondOnTheDomain) {
  EXPECT_FALSE(Settled(0ms, 2, 2));
  EXPECT_FALSE(Settled(299ms, 2, 2));
  EXPECT_TRUE(Settled(300ms, 2, 2));
  EXPECT_TRUE(Settled(10s, 2, 2));
}

TEST(Settled, NotWhileAnAliveServerWriterHasNotDelivered) {
  EXPECT_FALSE(Settled(1s, 1, 2));  // a second server discovered, its ServerInfo not yet in
  EXPECT_TRUE(Settled(1s, 2, 2));
  EXPECT_TRUE(Settled(1s, 2, 1));  // the liveliness count may lag the samples
}

}  // namespace
}  // namespace sleigh::client::routing
