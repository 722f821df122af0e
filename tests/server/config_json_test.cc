// sleighd's JSON config: values land in the struct, and every mistake is reported at load with
// the field's path.
#include <gtest/gtest.h>

#include "sleigh/server/config_json.h"

namespace sleigh::server {
namespace {

std::string ErrorOf(const std::string& json) {
  try {
    ParseConfig(json, "/etc/sleigh");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ConfigJson, ReadsEveryField) {
  const ServerConfig c = ParseConfig(R"({
    "name": "lab", "rate_hz": 50, "rtf": 2, "as_fast_as_possible": true, "paused": true,
    "state_decimation": 2, "status_decimation": 5, "capacity": 10,
    "defaults": {"torque_limit": 5, "command_timeout": 0.5, "rtol": 1e-7, "atol": 1e-9, "max_steps": 500},
    "dds": {"domain": 3, "config": "loop.xml"},
    "fleet": [
      {"id": "v1", "model": "viscous", "params": {"c": 1}, "init": {"u": 0.1}, "torque_limit": 2,
       "command_timeout": 0, "goal": "periodic:A=1,Omega=2"},
      {"model": "chaplygin"}
    ]})", "/etc/sleigh");
  EXPECT_EQ(c.name, "lab");
  EXPECT_EQ(c.rate_hz, 50.0);
  EXPECT_EQ(c.rtf, 2.0);
  EXPECT_TRUE(c.as_fast_as_possible);
  EXPECT_TRUE(c.start_paused);
  EXPECT_EQ(c.state_decimation, 2);
  EXPECT_EQ(c.capacity, 10);
  EXPECT_EQ(c.defaults.torque_limit, 5.0);
  EXPECT_EQ(c.defaults.integrator.max_steps_per_call, 500);
  EXPECT_EQ(c.domain, 3);
  EXPECT_EQ(c.dds_config, "/etc/sleigh/loop.xml");
  ASSERT_EQ(c.fleet.size(), 2u);
  EXPECT_EQ(c.fleet[0].params.at("c"), 1.0);
  EXPECT_EQ(c.fleet[0].init.at("u"), 0.1);
  EXPECT_EQ(*c.fleet[0].torque_limit, 2.0);
  ASSERT_TRUE(std::holds_alternative<control::PeriodicGoal>(c.fleet[0].goal));
  EXPECT_EQ(std::get<control::PeriodicGoal>(c.fleet[0].goal).torque.Omega, 2.0);
  EXPECT_TRUE(c.fleet[1].id.empty());
}

TEST(ConfigJson, ErrorsNameTheField) {
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous"}, {"model": "viscous", "params": {"m": -1}}]})"),
            "fleet[1].params.m: must be > 0, got -1");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "parms": {}}]})").rfind("fleet[0].parms: unknown key", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"rate_hz": "fast"})"), "rate_hz: must be a number");
  EXPECT_EQ(ErrorOf(R"({"rate_hz": 0})"), "rate_hz: must be > 0, got 0");
  EXPECT_EQ(ErrorOf(R"({"defaults": {"rtol": 3}})"), "defaults.rtol: must be in (0, 1)");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"id": "a"}]})"), "fleet[0].model: is required");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "hovercraft"}]})").rfind("fleet[0].model: unknown model 'hovercraft'", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "init": {"q": 1}}]})").rfind("fleet[0].init.q:", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "goal": "speed:v=-1"}]})").rfind("fleet[0].goal:", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"time_mode": "warp"})"), "time_mode: must be realtime, lockstep or synchronous, got 'warp'");
  EXPECT_EQ(ErrorOf(R"({"time_mode": "lockstep", "as_fast_as_possible": true})"),
            "as_fast_as_possible: cannot be combined with a lockstep time_mode");
  EXPECT_EQ(ErrorOf(R"({"lockstep_timeout": -1})").rfind("lockstep_timeout:", 0), 0u);
  {
    const ServerConfig c = ParseConfig(R"({"time_mode": "synchronous", "lockstep_timeout": 0})", "/etc/sleigh");
    EXPECT_EQ(c.time_mode, protocol::TimeMode::kSynchronous);
    EXPECT_EQ(c.lockstep_timeout, 0.0);
  }
  // A config has no command line: its grammar errors name the field, never sleighctl's --goal.
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "goal": "speed:w=1"}]})").rfind("fleet[0].goal speed:", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "goal": "orbit"}]})").find("--goal"), std::string::npos);
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "chaplygin", "goal": "periodic:A=1,Omega=1"}]})"),
            "fleet[0].goal: model 'chaplygin' has no actuator");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"id": "a", "model": "viscous"}, {"id": "a", "model": "viscous"}]})"),
            "fleet[1].id: 'a' appears twice in the fleet");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"id": "a b", "model": "viscous"}]})").rfind("fleet[0].id:", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"dds": {"domain": 300}})"), "domain: must be in 0..230");
  EXPECT_EQ(ErrorOf("{").rfind("not valid JSON", 0), 0u);
}

// Integers are range-checked before they are narrowed: 2^32 + 1 used to become 1 (a valid
// decimation) and 2^32 + 7 domain 7.
TEST(ConfigJson, IntegersOutOfRangeNameTheField) {
  EXPECT_EQ(ErrorOf(R"({"state_decimation": 4294967297})"),
            "state_decimation: must be an integer in -2147483648..2147483647, got 4294967297");
  EXPECT_EQ(ErrorOf(R"({"status_decimation": -4294967295})"),
            "status_decimation: must be an integer in -2147483648..2147483647, got -4294967295");
  EXPECT_EQ(ErrorOf(R"({"capacity": 4294967296})").rfind("capacity: must be an integer in", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"dds": {"domain": 4294967303}})").rfind("dds.domain: must be an integer in", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"defaults": {"max_steps": 18446744073709551615}})"),
            "defaults.max_steps: must be an integer in -9223372036854775808..9223372036854775807, got "
            "18446744073709551615");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "max_steps": 1.5}]})"), "fleet[0].max_steps: must be an integer");
  // In range for the type, out of range for the field: Validate's message.
  EXPECT_EQ(ErrorOf(R"({"state_decimation": 0})"), "state_decimation: must be >= 1");
}

// A number beyond a double is refused at parse time; it used to escape as nlohmann's out_of_range
// (sleighd exited 1 with "json.exception.out_of_range.406"). tests/fuzz/corpus/config_json/
// crash-number-overflow is the fuzzer's input.
TEST(ConfigJson, NumberOverflowIsAConfigError) {
  EXPECT_EQ(ErrorOf(R"({"rate_hz": 1e400})").rfind("not valid JSON: ", 0), 0u);
  EXPECT_NE(ErrorOf(R"({"rate_hz": 1e400})").find("1e400"), std::string::npos);
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "params": {"c": -1e311}}]})").rfind("not valid JSON: ", 0), 0u);
}

}  // namespace
}  // namespace sleigh::server
