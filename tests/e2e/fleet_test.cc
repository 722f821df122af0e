// Several processes on real DDS over loopback: sleighd, sleighctl runs, and this test as a
// subscriber. Three different models spawned through sleighctl stream their states at the
// configured rate; a kill shows in the catalogue of a reader that joins late.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <signal.h>

#include <map>
#include <set>
#include <thread>

#include "e2e_support.h"

namespace sleigh::testing {
namespace {

using namespace std::chrono_literals;

TEST(Fleet, SpawnThreeModelsStreamAtTheRateKillAndJoinLate) {
  Sleighd server(R"({"name": "e2e", "rate_hz": 100, "fleet": []})");
  // Three different models of the catalogue, each with its own parameters and start.
  const std::vector<std::vector<std::string>> spawns{
      {"spawn", "chaplygin", "--id", "c1", "--init", "u=0.5,omega=0.3"},
      {"spawn", "viscous", "--id", "v1", "--param", "c=1", "--goal", "periodic:A=2,Omega=1"},
      {"spawn", "compliant", "--id", "k1"}};
  for (const auto& s : spawns) {
    const RunResult r = Ctl(s);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, s[3] + "\n");
  }

  // Every instance's state arrives at 100 Hz: consecutive ticks 10 ms of simulated time apart.
  client::Client client(TestClientOptions());
  auto states = client.SubscribeState("", 64);
  std::map<std::string, std::vector<client::State>> got;
  // When each instance's first and last sample arrived: the rate counts from the first sample,
  // not from the subscription (discovery of the new reader takes a moment).
  std::map<std::string,
           std::pair<std::chrono::steady_clock::time_point, std::chrono::steady_clock::time_point>>
      arrived;
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < 2s)
    if (auto s = states->Next(100ms)) {
      const auto now = std::chrono::steady_clock::now();
      if (got[s->id].empty()) arrived[s->id].first = now;
      arrived[s->id].second = now;
      got[s->id].push_back(*s);
    }
  ASSERT_EQ(got.size(), 3u);
  for (const auto& [id, samples] : got) {
    ASSERT_GT(samples.size(), 10u) << id;
    size_t gaps = 0;
    for (size_t i = 1; i < samples.size(); ++i) {
      EXPECT_GT(samples[i].seq, samples[i - 1].seq) << id;
      EXPECT_NEAR((samples[i].t - samples[i - 1].t) /
                      static_cast<double>(samples[i].seq - samples[i - 1].seq),
                  0.01, 1e-9)
          << id;
      gaps += samples[i].seq != samples[i - 1].seq + 1;
    }
    // Loopback best-effort delivery loses next to nothing: at most 2 % of the samples.
    EXPECT_LE(gaps, samples.size() / 50) << id;
    // The tick rate seen from outside: 100 Hz, less the ticks a loaded 2-core machine makes the
    // server skip (measured up to 2 % at load 4); 10 % below is a real fault. Above: 1 % allows
    // 20 ms of delivery jitter between the first and the last sample (measured: 100.00 +- 0.02).
    const double wall =
        std::chrono::duration<double>(arrived[id].second - arrived[id].first).count();
    ASSERT_GT(wall, 1.0) << id;  // most of the 2 s window
    const double rate = static_cast<double>(samples.back().seq - samples.front().seq) / wall;
    EXPECT_GT(rate, 90.0) << id;
    EXPECT_LT(rate, 101.0) << id;
  }
  EXPECT_EQ(got["c1"].front().x.size(), 5u);
  EXPECT_EQ(got["k1"].front().x.size(), 7u);  // x y theta phi u omega1 omega2
  EXPECT_EQ(got["v1"].front().mode, client::ControlMode::kPeriodic);

  ASSERT_EQ(Ctl({"kill", "v1"}).status, 0);
  // A reader that joins now (a new process) sees the fleet as it is.
  const RunResult late = Ctl({"list", "--format", "jsonl"});
  ASSERT_EQ(late.status, 0) << late.err;
  std::map<std::string, nlohmann::json> seen;
  for (const auto& line : Lines(late.out)) {
    const auto j = nlohmann::json::parse(line);
    seen[j["id"].get<std::string>()] = j;
  }
  ASSERT_EQ(seen.size(), 2u) << late.out;
  EXPECT_EQ(seen["c1"]["model"], "chaplygin");
  EXPECT_EQ(seen["k1"]["model"], "compliant");
  EXPECT_EQ(seen["k1"]["state"],
            nlohmann::json({"x", "y", "theta", "phi", "u", "omega1", "omega2"}));
  EXPECT_EQ(seen["c1"]["params"]["m"], 1.0);
  // And the killed instance stops streaming.
  std::this_thread::sleep_for(100ms);
  while (states->Next(0ms)) {
  }
  std::set<std::string> after;
  const auto t1 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t1 < 300ms)
    if (auto s = states->Next(50ms)) after.insert(s->id);
  EXPECT_EQ(after, (std::set<std::string>{"c1", "k1"}));

  // SIGTERM: a clean shutdown, and the fleet leaves the catalogue with the server.
  server.process().Signal(SIGTERM);
  EXPECT_EQ(server.process().Wait(5s), 0) << server.process().err();
  EXPECT_NE(server.process().err().find("stopped cleanly"), std::string::npos);
  const auto deadline = std::chrono::steady_clock::now() + 3s;
  while (client.Info("c1", 0ms) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(20ms);
  EXPECT_FALSE(client.Info("c1", 0ms));
}

}  // namespace
}  // namespace sleigh::testing
