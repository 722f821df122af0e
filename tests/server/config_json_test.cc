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
    "security": {"dir": "identities/sim1"},
    "fleet": [
      {"id": "v1", "model": "viscous", "params": {"c": 1}, "init": {"u": 0.1}, "torque_limit": 2,
       "command_timeout": 0, "goal": "periodic:A=1,Omega=2"},
      {"model": "chaplygin"}
    ]})",
                                     "/etc/sleigh");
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
  EXPECT_EQ(c.security_dir,
            "/etc/sleigh/identities/sim1");  // relative to the file, like dds.config
  ASSERT_EQ(c.fleet.size(), 2u);
  EXPECT_EQ(c.fleet[0].params.at("c"), 1.0);
  EXPECT_EQ(c.fleet[0].init.at("u"), 0.1);
  EXPECT_EQ(*c.fleet[0].torque_limit, 2.0);
  ASSERT_TRUE(std::holds_alternative<control::PeriodicGoal>(c.fleet[0].goal));
  EXPECT_EQ(std::get<control::PeriodicGoal>(c.fleet[0].goal).torque.Omega, 2.0);
  EXPECT_TRUE(c.fleet[1].id.empty());
}

TEST(ConfigJson, ErrorsNameTheField) {
  EXPECT_EQ(
      ErrorOf(R"({"fleet": [{"model": "viscous"}, {"model": "viscous", "params": {"m": -1}}]})"),
      "fleet[1].params.m: must be > 0, got -1");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "parms": {}}]})")
                .rfind("fleet[0].parms: unknown key", 0),
            0u);
  EXPECT_EQ(ErrorOf(R"({"rate_hz": "fast"})"), "rate_hz: must be a number");
  EXPECT_EQ(ErrorOf(R"({"rate_hz": 0})"), "rate_hz: must be in [1, 10000] Hz, got 0");
  EXPECT_EQ(ErrorOf(R"({"defaults": {"rtol": 3}})"),
            "defaults.rtol: must be in [1e-12, 0.1], got 3");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"id": "a"}]})"), "fleet[0].model: is required");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "hovercraft"}]})")
                .rfind("fleet[0].model: unknown model 'hovercraft'", 0),
            0u);
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "init": {"q": 1}}]})")
                .rfind("fleet[0].init.q:", 0),
            0u);
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "goal": "speed:v=-1"}]})")
                .rfind("fleet[0].goal:", 0),
            0u);
  EXPECT_EQ(ErrorOf(R"({"time_mode": "warp"})"),
            "time_mode: must be realtime, lockstep or synchronous, got 'warp'");
  EXPECT_EQ(ErrorOf(R"({"time_mode": "lockstep", "as_fast_as_possible": true})"),
            "as_fast_as_possible: cannot be combined with a lockstep time_mode");
  EXPECT_EQ(ErrorOf(R"({"lockstep_timeout": -1})").rfind("lockstep_timeout:", 0), 0u);
  {
    const ServerConfig c =
        ParseConfig(R"({"time_mode": "synchronous", "lockstep_timeout": 0})", "/etc/sleigh");
    EXPECT_EQ(c.time_mode, protocol::TimeMode::kSynchronous);
    EXPECT_EQ(c.lockstep_timeout, 0.0);
  }
  // A config has no command line: its grammar errors name the field, never sleighctl's --goal.
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "goal": "speed:w=1"}]})")
                .rfind("fleet[0].goal speed:", 0),
            0u);
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "goal": "orbit"}]})").find("--goal"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "chaplygin", "goal": "periodic:A=1,Omega=1"}]})"),
            "fleet[0].goal: model 'chaplygin' has no actuator");
  EXPECT_EQ(
      ErrorOf(R"({"fleet": [{"id": "a", "model": "viscous"}, {"id": "a", "model": "viscous"}]})"),
      "fleet[1].id: 'a' appears twice in the fleet");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"id": "a b", "model": "viscous"}]})").rfind("fleet[0].id:", 0),
            0u);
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
  EXPECT_EQ(
      ErrorOf(R"({"dds": {"domain": 4294967303}})").rfind("dds.domain: must be an integer in", 0),
      0u);
  EXPECT_EQ(
      ErrorOf(R"({"defaults": {"max_steps": 18446744073709551615}})"),
      "defaults.max_steps: must be an integer in -9223372036854775808..9223372036854775807, got "
      "18446744073709551615");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "max_steps": 1.5}]})"),
            "fleet[0].max_steps: must be an integer");
  // In range for the type, out of range for the field: Validate's message.
  EXPECT_EQ(ErrorOf(R"({"state_decimation": 0})"), "state_decimation: must be >= 1");
}

// Issue 11, defects 1 and 2: the config's rate and rtf take the same bounds as `rate`.
TEST(ConfigJson, RateAndRtfMakeTicksOfAtMostOneSecond) {
  EXPECT_EQ(ErrorOf(R"({"rate_hz": 0.001})"), "rate_hz: must be in [1, 10000] Hz, got 0.001");
  EXPECT_EQ(ErrorOf(R"({"rtf": 1e6})").rfind("rtf: 1e+06 at 100 Hz makes a tick of 10000 s", 0),
            0u);
  EXPECT_EQ(ErrorOf(R"({"rtf": 1e-300})"), "rtf: must be in [0.001, 10000], got 1e-300");
  EXPECT_EQ(ErrorOf(R"({"rate_hz": 10, "rtf": 10})"), "no error");
}

// Issue 11, defect 6: `{"rate_hz": 1e400}` escaped as json.exception.out_of_range.406 (exit 1);
// duplicate keys were accepted (the last one won); an error echoed a 10 MB string in full.
TEST(ConfigJson, OverflowDuplicatesAndHugeValuesAreCleanErrors) {
  std::string error;
  EXPECT_NO_THROW(error = ErrorOf(R"({"rate_hz": 1e400})"));
  EXPECT_EQ(error, "rate_hz: number out of range (beyond +-1.8e308)");
  EXPECT_NO_THROW(error = ErrorOf(R"({"fleet": [{"model": "viscous", "params": {"c": -1e400}}]})"));
  EXPECT_EQ(error, "fleet[0].params.c: number out of range (beyond +-1.8e308)");
  EXPECT_EQ(ErrorOf(R"({"rtf": 1, "rtf": 2})"), "rtf: duplicate key");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "model": "chaplygin"}]})"),
            "fleet[0].model: duplicate key");
  EXPECT_EQ(ErrorOf(R"({"fleet": [{"model": "viscous", "params": {"c": 1, "c": 2}}]})"),
            "fleet[0].params.c: duplicate key");
  // The same key in two objects is not a duplicate.
  EXPECT_EQ(
      ErrorOf(R"({"fleet": [{"id": "a", "model": "viscous"}, {"id": "b", "model": "viscous"}]})"),
      "no error");
  const std::string huge(10 * 1024 * 1024, 'x');
  error = ErrorOf(R"({"fleet": [{"model": ")" + huge + R"("}]})");
  EXPECT_LT(error.size(), 400u) << error.size();
  EXPECT_EQ(error.rfind("fleet[0].model: unknown model 'xxx", 0), 0u) << error.substr(0, 100);
  error = ErrorOf(R"({"time_mode": ")" + huge + R"("})");
  EXPECT_LT(error.size(), 400u) << error.size();
}

// Issue 11, defect 6: `--config /dev/zero` read until memory ran out. A config is at most 1 MiB.
TEST(ConfigJson, AConfigFileIsBoundedInSize) {
  try {
    LoadConfig("/dev/zero");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/dev/zero: larger than 1 MiB; a config is a small JSON object");
  }
}

}  // namespace
}  // namespace sleigh::server
