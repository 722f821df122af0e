// sleigh-record, sleigh-replay and sleigh-analyze export as separate processes against a real
// sleighd on loopback DDS, the recordings read back by readers nobody here wrote: the official
// MCAP TypeScript reader (@mcap/core) and Foxglove's OMG IDL CDR decoder
// (@foxglove/omgidl-serialization), run under node by tests/record/mcap_check.js.
//
//   RoundTrip  one recording of a run with commands (requests, a torque writer, a goal on the
//              topic, a spawn, a kill, a rejected command): every topic's count and every state's
//              values as the test's own client saw them; the export; the replay seen by sleighctl
//   Crash      kill -9 of the recorder: the file reads up to its last complete chunk, within the
//              chunk period of the kill, and holds every message the recorder had reported
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <numeric>
#include <regex>
#include <set>
#include <thread>

#include "cdr.h"
#include "e2e_support.h"
#include "sleigh.h"
#include "sleigh/control/goal_grammar.h"
#include "sleigh/record/mcap_reader.h"
#include "sleigh/record/recording.h"

namespace sleigh::testing {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

const char* kConfig = R"({"name": "rec", "fleet": [
  {"id": "v", "model": "viscous", "goal": "speed:v=0.2"},
  {"id": "r", "model": "passive_rotor"}]})";

std::string TempMcap(const std::string& name) {
  return "/tmp/sleigh-record-test-" + name + "-" + std::to_string(getpid()) + ".mcap";
}

// node tests/record/mcap_check.js FILE [flags]: the official readers' view of a file, as JSON.
json OfficialRead(const std::string& path, const std::vector<std::string>& flags = {}) {
  setenv("NODE_PATH", SLEIGH_NODE_MODULES, 1);
  std::vector<std::string> argv{
      SLEIGH_NODE, std::string(SLEIGH_SOURCE_DIR) + "/tests/record/mcap_check.js", path};
  argv.insert(argv.end(), flags.begin(), flags.end());
  const RunResult r = Run(argv, 60s);
  if (r.status != 0)
    throw std::runtime_error("mcap_check.js failed (" + std::to_string(r.status) + "): " + r.err);
  return json::parse(r.out);
}

// The messages of `topic` as this project's own reader and decoder see them (for the checks the
// official decoder cannot make, see mcap_check.js).
template <class C>
std::vector<std::unique_ptr<record::CdrSample<C>>> OwnDecoded(const std::string& path,
                                                              const std::string& topic,
                                                              const dds_topic_descriptor_t& desc) {
  std::vector<std::unique_ptr<record::CdrSample<C>>> out;
  record::McapReader r(path);
  while (auto m = r.Next())
    if (r.channels().at(m->channel_id).topic == topic)
      out.push_back(std::make_unique<record::CdrSample<C>>(desc, m->data, m->size));
  return out;
}

// The messages counted on the recorder's last progress line ("... N messages (...").
long LastProgressCount(const std::string& err) {
  static const std::regex line(R"(sleigh-record: [0-9.]+ s  ([0-9]+) messages)");
  long n = -1;
  for (std::sregex_iterator it(err.begin(), err.end(), line), end; it != end; ++it)
    n = std::stol((*it)[1]);
  return n;
}

// Waits until the recorder has reported at least `messages` in its file.
bool WaitForRecorded(Process& recorder, long messages, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end && recorder.running()) {
    if (LastProgressCount(recorder.err()) >= messages) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',')
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

uint64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// ---------------------------------------------------------------------------------------------
// RoundTrip: one recording, several checks.

struct Seen {  // what the test's client saw, from before the recorder started to after it stopped
  std::mutex mu;
  std::map<std::string, std::map<uint64_t, client::State>> states;  // id -> seq -> state
  std::map<uint64_t, client::Clock> clocks;                         // tick -> clock
  std::map<uint64_t, client::Event> events;                         // seq -> event
};

struct Commands {               // what the test sent while recording
  int requests = 0;             // each one request and one reply
  std::vector<double> torques;  // on the torque topic, in order
  int goals = 0;                // on the goal topic
  std::vector<int> ops;         // the requests' Op values, in order
  int rejected_op = -1;         // the op of the one request the server refused
};

class RoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    path_ = TempMcap("roundtrip");
    seen_ = new Seen;
    commands_ = new Commands;
    {
      Sleighd server(kConfig);
      client::Client c(TestClientOptions());
      // Connected before the recording on both request topics (a client's first request on a
      // topic is preceded by a LIST handshake, Session::Connect; spawn, kill and world control go
      // on sleigh/admin), so its requests during the recording are exactly ours.
      c.List();
      c.Pause();
      c.Resume();
      std::vector<std::unique_ptr<client::Subscription>> subs;
      subs.push_back(std::make_unique<client::Subscription>(
          c.SubscribeState("", 256),
          std::function<void(const client::State&)>([](const client::State& s) {
            std::lock_guard<std::mutex> lock(seen_->mu);
            seen_->states[s.id][s.seq] = s;
          })));
      subs.push_back(std::make_unique<client::Subscription>(
          c.SubscribeClock(256),
          std::function<void(const client::Clock&)>([](const client::Clock& k) {
            std::lock_guard<std::mutex> lock(seen_->mu);
            seen_->clocks[k.tick] = k;
          })));
      subs.push_back(std::make_unique<client::Subscription>(
          c.SubscribeEvents(),
          std::function<void(const client::Event&)>([](const client::Event& e) {
            std::lock_guard<std::mutex> lock(seen_->mu);
            seen_->events[e.seq] = e;
          })));
      Process recorder({Bin("sleigh-record"), "--domain", std::to_string(TestDomain()),
                        "--compression", "zstd", "--progress", "0.1", path_});
      // Recording: the server's samples are in the file; the recorder has discovered every
      // participant of the domain, the test's client among them, by then.
      ASSERT_TRUE(WaitForRecorded(recorder, 200, 20s)) << recorder.err();
      std::this_thread::sleep_for(500ms);

      auto request = [&](protocol::Op op, auto&& call) {
        ++commands_->requests;
        commands_->ops.push_back(static_cast<int>(op));
        call();
      };
      request(protocol::Op::kSetGoal, [&] { c.SetGoal("v", control::ParseGoal("speed:v=0.25")); });
      client::SpawnOptions spawn;
      spawn.model = "viscous";
      spawn.id = "t";
      request(protocol::Op::kSpawn, [&] { c.Spawn(spawn); });
      spawn.model = "chaplygin";
      spawn.id = "c";
      spawn.init = {{"u", 0.3}};
      request(protocol::Op::kSpawn, [&] { c.Spawn(spawn); });
      {
        auto torque = c.MakeTorqueWriter("t", 0.5);
        std::this_thread::sleep_for(300ms);  // the recorder's torque reader matches it too
        for (int i = 1; i <= 20; ++i) {
          commands_->torques.push_back(0.01 * i);
          torque->Send(0.01 * i);
          std::this_thread::sleep_for(20ms);
        }
      }  // the writer goes: EV_TORQUE_WRITER_LOST
      c.SendGoal("v", control::ParseGoal("speed:v=0.3"));
      ++commands_->goals;
      request(protocol::Op::kPause, [&] { c.Pause(); });
      request(protocol::Op::kStep, [&] { c.Step(5); });
      request(protocol::Op::kResume, [&] { c.Resume(); });
      commands_->rejected_op = static_cast<int>(protocol::Op::kTorque);
      request(protocol::Op::kTorque,
              [&] { EXPECT_THROW(c.Torque("nobody", 1.0), client::RequestError); });
      request(protocol::Op::kKill, [&] { c.Kill("c"); });
      std::this_thread::sleep_for(700ms);

      recorder.Signal(SIGINT);
      ASSERT_EQ(recorder.Wait(15s), 0) << recorder.err();
      recorder_err_ = new std::string(recorder.err());
      std::this_thread::sleep_for(300ms);
    }  // subscriptions, client, server gone
    official_ = new json(OfficialRead(path_));
  }
  static void TearDownTestSuite() {
    std::remove(path_.c_str());
    delete seen_;
    delete commands_;
    delete official_;
    delete recorder_err_;
  }
  void SetUp() override {
    if (official_ == nullptr)
      GTEST_SKIP() << "the recording run failed (see the first test's output)";
  }

  static const json& Messages(const std::string& topic) { return (*official_)["messages"][topic]; }

  static inline std::string path_;
  static inline Seen* seen_ = nullptr;
  static inline Commands* commands_ = nullptr;
  static inline json* official_ = nullptr;
  static inline std::string* recorder_err_ = nullptr;
};

TEST_F(RoundTrip, TheOfficialReadersReadEveryMessageThroughTheIndexAndTheStream) {
  const json& o = *official_;
  EXPECT_EQ(o["header"]["profile"], "");
  EXPECT_TRUE(o["stream"]["footer"]);
  EXPECT_TRUE(o["stream"]["data_end"]);
  EXPECT_EQ(o["stream"]["bytes_remaining"], 0);
  ASSERT_TRUE(o.contains("indexed")) << o.dump().substr(0, 500);
  EXPECT_TRUE(o["indexed"]["ordered"]);
  EXPECT_GT(o["indexed"]["chunks"].get<int>(), 2);
  // The three views agree topic by topic: every message record, the indexes, the statistics.
  EXPECT_EQ(o["stream"]["counts"], o["indexed"]["counts"]);
  EXPECT_EQ(o["stream"]["counts"], o["indexed"]["statistics"]);
  long total = 0;
  for (const auto& [topic, n] : o["stream"]["counts"].items()) total += n.get<long>();
  EXPECT_EQ(o["indexed"]["message_count"].get<long>(), total);
  // Every default topic, and the kill as a catalogue entry leaving.
  for (const char* topic : {"sleigh/state", "sleigh/clock", "sleigh/instances", "sleigh/events",
                            "sleigh/torque", "sleigh/goal", "sleigh/request", "sleigh/admin",
                            "sleigh/reply", "sleigh/instances/disposed"})
    EXPECT_TRUE(o["stream"]["counts"].contains(topic)) << topic;
  // The recorder's own account of what it wrote, on its last line, is what the readers found.
  EXPECT_NE(recorder_err_->find("wrote " + path_ + ": " + std::to_string(total) + " messages"),
            std::string::npos)
      << *recorder_err_;
  // The CDR as it came off the wire: XCDR1 for the @final types, delimited XCDR2 (0x0009) for the
  // @appendable ones.
  EXPECT_EQ(o["encapsulations"]["sleigh/state"], json::array({1}));
  EXPECT_EQ(o["encapsulations"]["sleigh/clock"], json::array({1}));
  EXPECT_EQ(o["encapsulations"]["sleigh/torque"], json::array({1}));
  EXPECT_EQ(o["encapsulations"]["sleigh/instances"], json::array({9}));
  EXPECT_EQ(o["encapsulations"]["sleigh/request"], json::array({9}));
  // Foxglove's decoder reads every message of the types it supports. The version the registry
  // serves here (1.0.3) has two gaps: the DHEADER that XCDR2 puts before a sequence of
  // non-primitive elements (InstanceInfo.params and names, Reply.ids, SpawnArgs' lists) and a
  // union case without a member (LIST, PAUSE, RESUME requests). Only those messages may fail,
  // with those errors; our own decoder checks them (CommandsRequestsAndReplies...).
  for (const auto& [topic, u] : o["undecoded"].items()) {
    EXPECT_TRUE(topic == "sleigh/instances" || topic == "sleigh/instances/disposed" ||
                topic == "sleigh/reply" || topic == "sleigh/request" || topic == "sleigh/admin")
        << topic << ": " << u.dump();
    for (const json& m : Messages(topic))
      if (m.contains("error")) {
        const std::string e = m["error"];
        EXPECT_TRUE(e.find("Invalid typed array length") != std::string::npos ||
                    e.find("No matching case found in sleigh::RequestBody") != std::string::npos)
            << topic << ": " << e;
      }
  }
}

// Per instance, the recorded ticks are exactly the ticks the client saw in the same span, and each
// recorded state, decoded by Foxglove's decoder, has the values the client saw.
TEST_F(RoundTrip, StatesAndClocksAreWhatTheClientSawValueForValue) {
  std::lock_guard<std::mutex> lock(seen_->mu);
  std::map<std::string, std::vector<json>> recorded;
  for (const json& m : Messages("sleigh/state")) recorded[m["value"]["id"]].push_back(m["value"]);
  ASSERT_EQ(recorded.size(), 4u);  // v, r, and the spawned t and c
  for (auto& [id, states] : recorded) {
    const auto& client = seen_->states[id];
    std::set<uint64_t> recorded_seqs;
    for (const json& s : states) recorded_seqs.insert(s["seq"].get<uint64_t>());
    ASSERT_EQ(recorded_seqs.size(), states.size()) << id << ": a tick recorded twice";
    std::set<uint64_t> client_seqs;
    for (const auto& [seq, s] : client)
      if (seq >= *recorded_seqs.begin() && seq <= *recorded_seqs.rbegin()) client_seqs.insert(seq);
    EXPECT_EQ(recorded_seqs, client_seqs) << id;
    EXPECT_GT(states.size(), 20u) << id;
    int compared = 0;
    for (const json& r : states) {
      const auto it = client.find(r["seq"].get<uint64_t>());
      if (it == client.end()) continue;
      const client::State& s = it->second;
      ASSERT_EQ(r["t"].get<double>(), s.t) << id;
      ASSERT_EQ(r["x"].get<double>(), s.x[0]);
      ASSERT_EQ(r["y"].get<double>(), s.x[1]);
      ASSERT_EQ(r["theta"].get<double>(), s.x[2]);
      std::vector<double> rest = r["shape"].get<std::vector<double>>();
      for (double v : r["velocity"].get<std::vector<double>>()) rest.push_back(v);
      ASSERT_EQ(rest, std::vector<double>(s.x.begin() + 3, s.x.end())) << id;
      ASSERT_EQ(r["tau"].get<double>(), s.tau);
      ASSERT_EQ(r["lambda"].get<double>(), s.lambda);
      ASSERT_EQ(r["energy"].get<double>(), s.energy);
      ASSERT_EQ(r["mode"].get<int>(), static_cast<int>(s.mode));
      ASSERT_EQ(r["status"].get<int>(), static_cast<int>(s.status));
      ++compared;
    }
    EXPECT_EQ(compared, static_cast<int>(states.size())) << id;
  }
  std::set<uint64_t> ticks;
  for (const json& m : Messages("sleigh/clock")) {
    const json& k = m["value"];
    ticks.insert(k["tick"].get<uint64_t>());
    const auto it = seen_->clocks.find(k["tick"].get<uint64_t>());
    ASSERT_NE(it, seen_->clocks.end()) << k.dump();
    EXPECT_EQ(k["server"], "rec");
    EXPECT_EQ(k["sim_time"].get<double>(), it->second.sim_time);
    EXPECT_EQ(k["missed_ticks"].get<uint64_t>(), it->second.missed_ticks);
  }
  std::set<uint64_t> client_ticks;
  for (const auto& [tick, k] : seen_->clocks)
    if (tick >= *ticks.begin() && tick <= *ticks.rbegin()) client_ticks.insert(tick);
  EXPECT_EQ(ticks, client_ticks);
}

TEST_F(RoundTrip, CommandsRequestsAndRepliesAreEachRecordedOnce) {
  // Requests and replies, each as many as sent, in order, as both decoders read them. Requests
  // come on two topics (wire::RequestTopic: spawn, kill and world control on sleigh/admin, the
  // rest on sleigh/request); the one client's seq orders them as sent.
  auto requests = OwnDecoded<sleigh_Request>(path_, "sleigh/request", sleigh_Request_desc);
  for (auto& q : OwnDecoded<sleigh_Request>(path_, "sleigh/admin", sleigh_Request_desc))
    requests.push_back(std::move(q));
  const auto replies = OwnDecoded<sleigh_Reply>(path_, "sleigh/reply", sleigh_Reply_desc);
  ASSERT_EQ(requests.size(), static_cast<size_t>(commands_->requests));
  ASSERT_EQ(replies.size(), static_cast<size_t>(commands_->requests));
  json official = json::array();  // the same two topics, concatenated in the same order
  for (const char* topic : {"sleigh/request", "sleigh/admin"})
    for (const json& m : Messages(topic)) official.push_back(m);
  ASSERT_EQ(official.size(), requests.size());
  std::vector<size_t> sent(requests.size());  // sent[k]: the k-th request sent
  std::iota(sent.begin(), sent.end(), size_t{0});
  std::sort(sent.begin(), sent.end(),
            [&](size_t a, size_t b) { return requests[a]->get().seq < requests[b]->get().seq; });
  const std::map<int, std::string> member{{static_cast<int>(protocol::Op::kSpawn), "spawn"},
                                          {static_cast<int>(protocol::Op::kSetGoal), "goal"},
                                          {static_cast<int>(protocol::Op::kTorque), "torque"},
                                          {static_cast<int>(protocol::Op::kStep), "step"},
                                          {static_cast<int>(protocol::Op::kKill), "kill"}};
  int refused = 0, cross_checked = 0;
  for (size_t i = 0; i < requests.size(); ++i) {
    const sleigh_Request& q = requests[sent[i]]->get();
    const sleigh_Reply& a = replies[i]->get();
    EXPECT_EQ(static_cast<int>(q.body._d), commands_->ops[i]) << i;
    EXPECT_EQ(a.seq, q.seq);
    EXPECT_TRUE(std::equal(std::begin(a.client), std::end(a.client), std::begin(q.client)));
    EXPECT_STREQ(a.server, "rec");
    EXPECT_EQ(static_cast<int>(a.op), commands_->ops[i]);
    if (a.code != sleigh_ERR_OK) {
      ++refused;
      EXPECT_EQ(static_cast<int>(a.op), commands_->rejected_op);
      EXPECT_EQ(static_cast<int>(a.code), static_cast<int>(protocol::ErrorCode::kUnknownInstance));
    }
    if (official[sent[i]].contains("value")) {  // what Foxglove's decoder read agrees
      const json& v = official[sent[i]]["value"];
      EXPECT_EQ(v["seq"].get<uint64_t>(), q.seq);
      ASSERT_TRUE(member.count(commands_->ops[i])) << v.dump();
      EXPECT_TRUE(v["body"].contains(member.at(commands_->ops[i]))) << v.dump();
      ++cross_checked;
    }
  }
  EXPECT_EQ(refused, 1);
  EXPECT_GE(cross_checked, 4);  // set goal, torque, step, kill
  std::vector<double> torques;
  for (const json& m : Messages("sleigh/torque")) {
    EXPECT_EQ(m["value"]["id"], "t");
    torques.push_back(m["value"]["tau"].get<double>());
  }
  EXPECT_EQ(torques, commands_->torques);
  ASSERT_EQ(Messages("sleigh/goal").size(), static_cast<size_t>(commands_->goals));
  EXPECT_EQ(Messages("sleigh/goal")[0]["value"]["id"], "v");
  EXPECT_EQ(Messages("sleigh/goal")[0]["value"]["spec"]["speed_heading"]["speed"], 0.3);
  // The catalogue: both configured instances from its history, both spawns, and the kill.
  std::set<std::string> ids;
  for (const auto& e :
       OwnDecoded<sleigh_InstanceInfo>(path_, "sleigh/instances", sleigh_InstanceInfo_desc))
    ids.insert(e->get().id);
  EXPECT_EQ(ids, (std::set<std::string>{"c", "r", "t", "v"}));
  const auto gone =
      OwnDecoded<sleigh_InstanceInfo>(path_, record::kInstancesDisposed, sleigh_InstanceInfo_desc);
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_STREQ(gone[0]->get().id, "c");
}

TEST_F(RoundTrip, EventsAreTheClientsOverTheRecordedSpan) {
  std::lock_guard<std::mutex> lock(seen_->mu);
  std::vector<uint64_t> seqs;
  std::set<int> kinds;
  for (const json& m : Messages("sleigh/events")) {
    const json& e = m["value"];
    seqs.push_back(e["seq"].get<uint64_t>());
    kinds.insert(e["kind"].get<int>());
    const auto it = seen_->events.find(e["seq"].get<uint64_t>());
    ASSERT_NE(it, seen_->events.end()) << e.dump();
    EXPECT_EQ(e["text"], it->second.text);
    EXPECT_EQ(e["kind"].get<int>(), static_cast<int>(it->second.kind));
  }
  ASSERT_FALSE(seqs.empty());
  for (size_t i = 1; i < seqs.size(); ++i)
    EXPECT_EQ(seqs[i], seqs[i - 1] + 1) << "an event missing";
  EXPECT_EQ(seqs.back(), seen_->events.rbegin()->first);
  for (auto k : {protocol::EventKind::kSpawned, protocol::EventKind::kKilled,
                 protocol::EventKind::kGoalSet, protocol::EventKind::kTorqueWriterLost,
                 protocol::EventKind::kWorldChanged, protocol::EventKind::kCommandRejected})
    EXPECT_TRUE(kinds.count(static_cast<int>(k))) << protocol::ToString(k);
}

std::vector<std::string> ExportRows(const std::string& path, const std::string& id) {
  const RunResult r =
      testing::Run({Bin("sleigh-analyze"), "export", path, "--id", id, "--format", "csv"});
  EXPECT_EQ(r.status, 0) << r.err;
  return Lines(r.out);
}

TEST_F(RoundTrip, ExportPrintsEveryRecordedStateInTheColumnsOfSimulate) {
  const auto rows = ExportRows(path_, "v");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0], "t,x,y,theta,u,omega,tau,lambda,energy");
  std::vector<json> recorded;
  for (const json& m : Messages("sleigh/state"))
    if (m["value"]["id"] == "v") recorded.push_back(m["value"]);
  ASSERT_EQ(rows.size(), recorded.size() + 1);
  for (size_t i = 0; i < recorded.size(); ++i) {
    std::vector<double> v;
    for (const auto& f : SplitCsv(rows[i + 1])) v.push_back(std::stod(f));
    ASSERT_EQ(v.size(), 9u);
    const json& s = recorded[i];
    const double expect[] = {s["t"],           s["x"],
                             s["y"],           std::remainder(s["theta"].get<double>(), 2 * M_PI),
                             s["velocity"][0], s["velocity"][1],
                             s["tau"],         s["lambda"],
                             s["energy"]};
    for (int k = 0; k < 9; ++k)
      ASSERT_NEAR(v[k], expect[k], 1e-9 * (1 + std::fabs(expect[k]))) << rows[i + 1];
  }
}

// The replay is the recorded server to a client that joins now: sleighctl lists its fleet, echoes
// an instance's recorded states in order, and gets BAD_REQUEST for a command.
TEST_F(RoundTrip, ReplayIsSeenBySleighctlAsTheRecording) {
  Process replay({Bin("sleigh-replay"), "--domain", std::to_string(TestDomain()), "--loop", path_});
  const RunResult list = Ctl({"list", "--format", "jsonl"});
  ASSERT_EQ(list.status, 0) << list.err << replay.err();
  EXPECT_NE(list.out.find("\"id\":\"v\""), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("\"server\":\"rec\""), std::string::npos) << list.out;

  const RunResult echo = Ctl({"echo", "v", "--count", "60", "--format", "csv"});
  ASSERT_EQ(echo.status, 0) << echo.err << replay.err();
  const auto seen = Lines(echo.out);
  const auto rows = ExportRows(path_, "v");
  ASSERT_EQ(seen.size(), 61u);
  EXPECT_EQ(seen[0], rows[0]);  // the same columns
  // The 60 states echoed are 60 consecutive recorded states (the loop may wrap once).
  std::vector<std::string> twice(rows.begin() + 1, rows.end());
  twice.insert(twice.end(), rows.begin() + 1, rows.end());
  const auto start = std::find(twice.begin(), twice.end(), seen[1]);
  ASSERT_NE(start, twice.end()) << "echoed a state that is not in the recording: " << seen[1];
  ASSERT_LE(static_cast<size_t>(start - twice.begin()) + 60, twice.size());
  EXPECT_EQ(std::vector<std::string>(seen.begin() + 1, seen.end()),
            std::vector<std::string>(start, start + 60));

  const RunResult torque = Ctl({"torque", "v", "1"});
  EXPECT_EQ(torque.status, 10 + static_cast<int>(protocol::ErrorCode::kBadRequest)) << torque.err;
  EXPECT_NE(torque.err.find("replay"), std::string::npos) << torque.err;
  EXPECT_TRUE(replay.running()) << replay.err();
}

// ---------------------------------------------------------------------------------------------
// Crash

TEST(Crash, KillNineLeavesAFileReadableUpToItsLastCompleteChunk) {
  const std::string path = TempMcap("crash");
  Sleighd server(kConfig);
  Process recorder(
      {Bin("sleigh-record"), "--domain", std::to_string(TestDomain()), "--progress", "0.05", path});
  ASSERT_TRUE(WaitForRecorded(recorder, 1500, 30s)) << recorder.err();  // a few chunks in
  std::this_thread::sleep_for(700ms);
  const long acknowledged = LastProgressCount(recorder.err());
  const uint64_t killed_at = NowNs();
  recorder.Signal(SIGKILL);
  ASSERT_EQ(recorder.Wait(5s), 128 + SIGKILL);

  EXPECT_FALSE(record::ReadSummary(path).has_value());  // no summary: it never closed
  record::McapReader reader(path);
  long messages = 0;
  uint64_t last = 0;
  while (auto m = reader.Next()) {
    ++messages;
    last = std::max(last, m->log_time);
  }
  EXPECT_GE(messages, acknowledged) << "a message the recorder had reported is missing";
  const double lost_window = static_cast<double>(killed_at - last) * 1e-9;
  std::printf(
      "kill -9: %ld messages readable (%ld reported before the kill), the last %.3f s before the "
      "kill\n",
      messages, acknowledged, lost_window);
  EXPECT_LT(lost_window, 1.0);
  // The official stream reader finds the same messages and stops cleanly at the cut.
  const json o = OfficialRead(path, {"--no-index"});
  long official = 0;
  for (const auto& [topic, n] : o["stream"]["counts"].items()) official += n.get<long>();
  EXPECT_EQ(official, messages);
  EXPECT_FALSE(o["stream"]["footer"]);
  // And the export reads it, saying it was cut.
  const RunResult exported = testing::Run({Bin("sleigh-analyze"), "export", path, "--id", "v"});
  EXPECT_EQ(exported.status, 0) << exported.err;
  EXPECT_NE(exported.err.find("cut short"), std::string::npos) << exported.err;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace sleigh::testing
