// Several servers, one fleet: three sleighd processes on one DDS domain (real Cyclone over
// loopback) and clients in this process and in sleighctl runs. Spawns without a server spread
// over the servers; ids stay unique across them; one client lists every server's instances and
// reaches each instance's server; a server killed with SIGKILL leaves the catalogue within the
// catalogue lease while the others keep stepping on time; restarted under its name, it rejoins.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <signal.h>

#include <map>
#include <memory>
#include <set>
#include <thread>

#include "e2e_support.h"

namespace sleigh::testing {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const std::vector<std::string> kNames{"s-a", "s-b", "s-c"};

std::unique_ptr<Sleighd> Start(const std::string& name) {
  return std::make_unique<Sleighd>(R"({"name": ")" + name + R"(", "rate_hz": 100, "fleet": []})");
}

// Waits until `client` sees exactly `want` alive servers (by name), within `limit`.
bool SeeServers(client::Client& client, const std::set<std::string>& want,
                std::chrono::milliseconds limit) {
  const auto end = Clock::now() + limit;
  for (;;) {
    std::set<std::string> seen;
    for (const auto& s : client.Servers(0ms)) seen.insert(s.name);
    if (seen == want) return true;
    if (Clock::now() >= end) return false;
    std::this_thread::sleep_for(10ms);
  }
}

// Instances per server in the catalogue the client holds now.
std::map<std::string, int> PerServer(client::Client& client) {
  std::map<std::string, int> n;
  for (const auto& info : client.CatalogueNow()) ++n[info.server];
  return n;
}

class MultiServer : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const auto& name : kNames) servers_[name] = Start(name);
    ASSERT_TRUE(SeeServers(client_, {kNames.begin(), kNames.end()}, 5s));
  }
  std::string Spawn(const std::string& id = "", const std::string& on = "") {
    client::SpawnOptions o;
    o.model = "viscous";
    o.id = id;
    o.server = on;
    return client_.Spawn(o);
  }

  std::map<std::string, std::unique_ptr<Sleighd>> servers_;
  client::Client client_{TestClientOptions()};
};

TEST_F(MultiServer, PlacementSpreadsSpawnsAndIdsStayUnique) {
  // Three spawns without a server (and without ids) land on three different servers, six on
  // two each; the generated ids do not collide across servers.
  std::set<std::string> ids;
  std::set<std::string> first_three;
  for (int i = 0; i < 6; ++i) {
    ids.insert(Spawn());
    if (i == 2) {
      for (const auto& [server, n] : PerServer(client_)) first_three.insert(server);
      EXPECT_EQ(first_three.size(), 3u);
    }
  }
  EXPECT_EQ(ids.size(), 6u);
  EXPECT_EQ(PerServer(client_), (std::map<std::string, int>{{"s-a", 2}, {"s-b", 2}, {"s-c", 2}}));
  for (const auto& info : client_.CatalogueNow()) EXPECT_EQ(ids.count(info.id), 1u) << info.id;

  // An id that lives on s-a is refused on s-b (and through placement), naming s-a; nothing new
  // appears anywhere.
  const std::string holder = Spawn("dup", "s-a");
  ASSERT_EQ(holder, "dup");
  const RunResult on_b = Ctl({"spawn", "viscous", "--id", "dup", "--on", "s-b"});
  EXPECT_EQ(on_b.status, 12) << on_b.err;
  EXPECT_NE(on_b.err.find("DUPLICATE_ID"), std::string::npos) << on_b.err;
  EXPECT_NE(on_b.err.find("server 's-a'"), std::string::npos) << on_b.err;
  try {
    Spawn("dup");
    ADD_FAILURE() << "a second 'dup' was spawned";
  } catch (const client::RequestError& e) {
    EXPECT_EQ(e.code(), client::ErrorCode::kDuplicateId) << e.what();
  }
  EXPECT_EQ(PerServer(client_), (std::map<std::string, int>{{"s-a", 3}, {"s-b", 2}, {"s-c", 2}}));
}

TEST_F(MultiServer, OneClientSeesEveryServerAndReachesEachInstancesServer) {
  const std::string a = Spawn("on-a", "s-a");
  const std::string b = Spawn("on-b", "s-b");
  const std::string c = Spawn("on-c", "s-c");

  // sleighctl list (a new process) shows all three with their servers.
  const RunResult list = Ctl({"list", "--format", "jsonl"});
  ASSERT_EQ(list.status, 0) << list.err;
  std::map<std::string, std::string> where;
  for (const auto& line : Lines(list.out)) {
    const auto j = nlohmann::json::parse(line);
    where[j["id"].get<std::string>()] = j["server"].get<std::string>();
  }
  EXPECT_EQ(where, (std::map<std::string, std::string>{
                       {"on-a", "s-a"}, {"on-b", "s-b"}, {"on-c", "s-c"}}));
  const RunResult echo = Ctl({"echo", "--all", "--duration", "1.5", "--format", "csv"});
  ASSERT_EQ(echo.status, 0) << echo.err;
  std::set<std::string> echoed;
  for (const auto& line : Lines(echo.out))
    if (line.rfind("id,", 0) != 0)
      echoed.insert(line.substr(0, line.find(',', line.find(',') + 1)));
  EXPECT_EQ(echoed, (std::set<std::string>{"on-a,s-a", "on-b,s-b", "on-c,s-c"}));

  // A client whose first request went to s-a reaches the instance on s-b: torque, reset, kill.
  client::Client other(TestClientOptions());
  ASSERT_TRUE(SeeServers(other, {kNames.begin(), kNames.end()}, 5s));
  other.Pause("s-a");  // its first requests go to s-a
  other.Resume("s-a");
  EXPECT_EQ(other.server(), "s-a");
  other.Torque(b, 0.5);
  EXPECT_EQ(other.server(), "s-b");
  auto states = other.SubscribeState(b, 1);
  ASSERT_TRUE(
      NextWhere<client::State>(*states, [](const client::State& s) { return s.tau == 0.5; }));
  const auto info = other.Info(b, 1s);
  ASSERT_TRUE(info);
  EXPECT_EQ(info->mode, client::ControlMode::kExternal);
  EXPECT_EQ(other.Info(a, 1s)->mode, client::ControlMode::kNone);  // the others untouched
  const RunResult kill = Ctl({"kill", c});
  EXPECT_EQ(kill.status, 0) << kill.err;
  EXPECT_EQ(other.List(), (std::vector<std::string>{a, b}));

  // World control with three servers needs a name; with one it goes there only.
  const RunResult pause = Ctl({"pause"});
  EXPECT_EQ(pause.status, 20) << pause.err;
  EXPECT_NE(pause.err.find("s-a, s-b, s-c"), std::string::npos) << pause.err;
  EXPECT_EQ(Ctl({"--server", "s-c", "pause"}).status, 0);
  std::map<std::string, bool> paused;
  const auto end = Clock::now() + 3s;
  while (paused["s-c"] == false && Clock::now() < end) {
    for (const auto& s : other.Servers(0ms)) paused[s.name] = s.paused;
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(paused, (std::map<std::string, bool>{{"s-a", false}, {"s-b", false}, {"s-c", true}}));
}

TEST_F(MultiServer, AKilledServerLeavesWithinTheLeaseTheOthersKeepSteppingARestartRejoins) {
  for (const auto& name : kNames) {
    Spawn(name + "-1", name);
    Spawn(name + "-2", name);
  }
  ASSERT_EQ(client_.CatalogueNow().size(), 6u);
  // Deep enough (2.5 s of ticks) that this process falling behind on a loaded machine loses no
  // sample: a gap then means a state that was never published.
  auto states = client_.SubscribeState("", 256);
  auto clocks = client_.SubscribeClock();
  // States of the survivors from 1 s before the kill to 3.5 s after it, and every server's
  // clock (tick, and its own wall time: the tick rate as the server kept it, whatever the delay
  // in reaching this process) with the moment it arrived.
  std::map<std::string, std::vector<client::State>> got;
  struct Tick {
    Clock::time_point arrived;
    client::Clock clock;
  };
  std::map<std::string, std::vector<Tick>> ticks;
  auto take = [&](std::chrono::milliseconds wait) {
    if (auto s = states->Next(wait)) got[s->id].push_back(*s);
    while (auto c = clocks->Next(0ms)) ticks[c->server].push_back({Clock::now(), *c});
  };
  auto collect = [&](Clock::time_point until) {
    while (Clock::now() < until) take(20ms);
  };
  collect(Clock::now() + 1s);

  servers_["s-b"]->process().Signal(SIGKILL);
  const auto killed = Clock::now();
  EXPECT_EQ(servers_["s-b"]->process().Wait(2s), 128 + SIGKILL);
  // Its instances and its ServerInfo leave once its catalogue lease (wire::kCatalogueLease, 2 s)
  // lapses; the bound is the lease plus 1 s for delivery and a loaded machine.
  std::optional<double> gone_after;
  while (Clock::now() - killed < 5s) {
    auto per = PerServer(client_);
    if (per.count("s-b") == 0) {
      gone_after = std::chrono::duration<double>(Clock::now() - killed).count();
      break;
    }
    take(5ms);
  }
  ASSERT_TRUE(gone_after) << "s-b's instances still in the catalogue 5 s after SIGKILL";
  std::printf("s-b's instances left the catalogue %.3f s after SIGKILL\n", *gone_after);
  EXPECT_LE(*gone_after, 3.0);
  // And it is the lease that tells (kill -9 sends no goodbye): s-b asserted its liveliness at
  // most 0.1 s before the kill, so nothing can lapse much earlier than one lease after it; half
  // a lease is the margin.
  EXPECT_GE(*gone_after, 1.0);
  EXPECT_TRUE(SeeServers(client_, {"s-a", "s-c"}, 1s));  // its ServerInfo left with the same lease
  EXPECT_EQ(PerServer(client_), (std::map<std::string, int>{{"s-a", 2}, {"s-c", 2}}));
  collect(killed + 3500ms);

  // The survivors stepped on undisturbed: every tick published (consecutive seqs, 10 ms of
  // simulated time each), and more than 90 ticks per second of the server's own wall clock from
  // 0.5 s after the kill on (the rate a 2-core machine under load keeps; see
  // Fleet.SpawnThreeModelsStreamAtTheRateKillAndJoinLate).
  for (const std::string id : {"s-a-1", "s-a-2", "s-c-1", "s-c-2"}) {
    const auto& samples = got[id];
    ASSERT_GT(samples.size(), 200u) << id;
    size_t gaps = 0;
    for (size_t i = 1; i < samples.size(); ++i) {
      ASSERT_GT(samples[i].seq, samples[i - 1].seq) << id;
      EXPECT_NEAR((samples[i].t - samples[i - 1].t) /
                      static_cast<double>(samples[i].seq - samples[i - 1].seq),
                  0.01, 1e-9)
          << id;
      gaps += samples[i].seq != samples[i - 1].seq + 1;
    }
    EXPECT_LE(gaps, samples.size() / 50) << id;  // best-effort loopback loses next to nothing
    EXPECT_EQ(samples.back().mode, client::ControlMode::kNone) << id;
  }
  for (const std::string server : {"s-a", "s-c"}) {
    std::vector<client::Clock> after;
    for (const auto& t : ticks[server])
      if (t.arrived - killed >= 500ms) after.push_back(t.clock);
    ASSERT_GE(after.size(), 2u) << server;
    const double wall = after.back().wall_time - after.front().wall_time;
    ASSERT_GE(wall, 1.0) << server;
    const double rate = static_cast<double>(after.back().tick - after.front().tick) / wall;
    std::printf(
        "%s: %.1f ticks/s over the %.2f s from 0.5 s after the kill, %llu missed\n", server.c_str(),
        rate, wall,
        static_cast<unsigned long long>(after.back().missed_ticks - after.front().missed_ticks));
    EXPECT_GT(rate, 90.0) << server;
    EXPECT_LT(rate, 101.0) << server;
  }

  // Restarted under its name, s-b rejoins: its ServerInfo is back, it takes a spawn, and its
  // old ids are free again.
  servers_["s-b"] = Start("s-b");
  EXPECT_TRUE(SeeServers(client_, {kNames.begin(), kNames.end()}, 5s));
  EXPECT_EQ(Spawn("s-b-1", "s-b"), "s-b-1");
  const auto info = client_.Info("s-b-1", 2s);
  ASSERT_TRUE(info);
  EXPECT_EQ(info->server, "s-b");
  EXPECT_EQ(client_.List().size(), 5u);
}

}  // namespace
}  // namespace sleigh::testing

namespace sleigh::testing {
namespace {

// Issue 11, defect 4: two `sleighd --name twin` on one domain both ran; every command ran twice
// and every spawn timed out. The second refuses to start: exit 2, one line naming the name.
TEST(ServerNames, ASecondServerOfOneNameRefusesToStart) {
  const auto first = std::make_unique<Sleighd>(R"({"name": "twin", "rate_hz": 100, "fleet": []})");
  TempFile config(R"({"name": "twin", "fleet": []})");
  const RunResult second = testing::Run(
      {Bin("sleighd"), "--config", config.path(), "--domain", std::to_string(TestDomain())},
      std::chrono::seconds(20));
  EXPECT_EQ(second.status, 2) << second.err;
  EXPECT_NE(second.err.find("sleighd: error: name: a server named 'twin' is already running"),
            std::string::npos)
      << second.err;
  EXPECT_TRUE(first->process().running());
  // The first serves on, alone.
  const RunResult list = Ctl({"--server", "twin", "list"});
  EXPECT_EQ(list.status, 0) << list.err;
}

}  // namespace
}  // namespace sleigh::testing
