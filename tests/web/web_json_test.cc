// What the browser reads: every protocol field by the shared printer, a catalogue entry's goal
// with the geometry the map draws, the frame and the error answers.
#include "web_json.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "sleigh/json/fields_json.h"

namespace sleigh::web {
namespace {

using nlohmann::json;

TEST(WebJson, TheCatalogueCarriesEachPathGoalsGeometry) {
  protocol::InstanceInfo circle;
  circle.id = "circler";
  control::PathGoal g;
  g.path = control::CirclePath{1.0, -2.0, 10.0, true};
  g.speed = 0.3;
  circle.goal = g;
  protocol::InstanceInfo wp;
  wp.id = "wp";
  control::PathGoal w;
  w.path = control::WaypointPath{{{0.0, 0.0}, {4.0, 1.5}}};
  wp.goal = w;
  protocol::InstanceInfo line;
  line.id = "line";
  control::PathGoal l;
  l.path = control::LinePath{0.0, 1.0, 0.5};
  line.goal = l;
  protocol::InstanceInfo speed;
  speed.id = "cruiser";
  speed.goal = control::SpeedHeadingGoal{0.3};  // heading unset: null

  const json j = json::parse(CatalogueJson({circle, wp, line, speed, protocol::InstanceInfo{}}));
  ASSERT_EQ(j.size(), 5u);
  EXPECT_EQ(j[0]["goal"]["kind"], "path");
  EXPECT_EQ(j[0]["goal"]["path"]["kind"], "circle");
  EXPECT_EQ(j[0]["goal"]["path"]["cx"], 1.0);
  EXPECT_EQ(j[0]["goal"]["path"]["radius"], 10.0);
  EXPECT_EQ(j[0]["goal"]["path"]["clockwise"], true);
  EXPECT_EQ(j[0]["goal"]["speed"], 0.3);
  EXPECT_EQ(j[1]["goal"]["path"]["points"], json::parse("[[0,0],[4,1.5]]"));
  EXPECT_EQ(j[1]["goal"]["end"], "stop");
  EXPECT_EQ(j[2]["goal"]["path"]["direction"], 0.5);
  EXPECT_EQ(j[3]["goal"]["kind"], "speed_heading");
  EXPECT_TRUE(j[3]["goal"]["heading"].is_null());
  EXPECT_EQ(j[4]["goal"], json::parse(R"({"kind":"none"})"));
  // Every field of the type, by VisitFields: the page reads the names sleighctl prints.
  size_t fields = 0;
  protocol::InstanceInfo::VisitFields(circle, [&](const char* name, const auto&) {
    EXPECT_TRUE(j[0].contains(name)) << name;
    ++fields;
  });
  EXPECT_EQ(j[0].size(), fields);
}

TEST(WebJson, AFrameHoldsStatesClocksAndServersWithNonFiniteAsNull) {
  protocol::State s;
  s.id = "v1";
  s.x = {1.0, 2.0, 0.25, 0.1, 0.2};
  s.tau = std::nan("");
  protocol::Clock c;
  c.server = "lab";
  c.sim_time = 12.5;
  c.missed_ticks = 3;
  protocol::ServerInfo info;
  info.name = "lab";
  const json f = json::parse(FrameJson(7, 1.5, FrameBodyJson({s}, {c}, {info})));
  EXPECT_EQ(f["seq"], 7);
  EXPECT_EQ(f["wall"], 1.5);
  EXPECT_GT(f["sent"].get<double>(), 1.6e12);  // ms since the epoch
  EXPECT_EQ(f["states"][0]["x"], json::parse("[1,2,0.25,0.1,0.2]"));
  EXPECT_TRUE(f["states"][0]["tau"].is_null());
  EXPECT_EQ(f["states"][0]["mode"], "none");
  EXPECT_EQ(f["clocks"][0]["missed_ticks"], 3);
  EXPECT_EQ(f["servers"][0]["name"], "lab");
}

// The frames' text printer (AppendFieldsJson) against the tree (FieldsJson): the same fields in
// the same order with the same values, strings escaped as Dump escapes them.
template <class T>
void ExpectSameJson(const T& value) {
  using nlohmann::ordered_json;
  std::string text;
  sleigh::json::AppendFieldsJson(&text, value);
  EXPECT_EQ(ordered_json::parse(text),
            ordered_json::parse(sleigh::json::Dump(sleigh::json::FieldsJson(value))))
      << text;
}

TEST(WebJson, TheTextPrinterParsesAsTheTree) {
  protocol::State s;
  s.id = "v1";
  s.seq = 1234567890123ull;
  s.t = 1.0 / 3.0;
  s.x = {1e-7, -2.5e21, 0.25, std::nan(""), -0.0, 12345.678901234};
  s.tau = INFINITY;
  s.mode = protocol::ControlMode::kPath;
  ExpectSameJson(s);
  ExpectSameJson(protocol::State{});  // empty lists and strings

  protocol::InstanceInfo info;
  info.id = "circler";
  info.params = {{"c", 1.0}, {"m", 0.1}};
  info.velocity_names = {"u", "omega"};
  control::PathGoal g;
  g.path = control::WaypointPath{{{0.0, 0.5}, {4.0, -1.5}}};
  info.goal = g;
  ExpectSameJson(info);

  protocol::Event e;
  e.text = "quote \" backslash \\ tab \t bell \a é and a lone byte \xff";
  e.kind = protocol::EventKind::kCommandRejected;
  ExpectSameJson(e);

  protocol::Clock c;
  c.server = "lab";
  c.missed_ticks = 3;
  c.paused = true;
  ExpectSameJson(c);
  protocol::ServerInfo server;
  server.models = {"viscous", "chaplygin"};
  ExpectSameJson(server);
}

TEST(WebJson, FocusAndErrors) {
  PlotSample p;
  p.t = 2.0;
  p.omega = std::nan("");
  const json f = json::parse(FocusJson("v1", std::nullopt, {p}));
  EXPECT_EQ(f["id"], "v1");
  EXPECT_TRUE(f["controller"].is_null());
  EXPECT_EQ(f["samples"][0]["t"], 2.0);
  EXPECT_TRUE(f["samples"][0]["omega"].is_null());
  const json e = json::parse(
      ErrorJson(protocol::ErrorCode::kInvalidTorque, "tau: must be finite, got nan", true));
  EXPECT_EQ(
      e,
      json::parse(
          R"({"ok":false,"code":"INVALID_TORQUE","message":"tau: must be finite, got nan","sent":true})"));
  EXPECT_EQ(JsonArray({}), "[]");
}

}  // namespace
}  // namespace sleigh::web
