// sleighctl's printers: one JSON object per line, whatever the wire delivered.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sleigh/ctl/output.h"

namespace sleigh::ctl {
namespace {

// An event text cut inside a UTF-8 character (by an older server) or otherwise invalid: the line
// is still printed, with U+FFFD in place of the bad bytes (nlohmann's dump used to throw
// type_error 316 and sleighctl events ended with an error).
TEST(CtlOutput, EventsWithInvalidUtf8StillPrint) {
  client::Event e;
  e.server = "s";
  e.text = "cut in the middle: \xc3";
  std::string line;
  ASSERT_NO_THROW(line = EventJson(e));
  const auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["text"].get<std::string>(), "cut in the middle: \xef\xbf\xbd");
  e.text = "caf\xc3\xa9";  // valid text is unchanged
  EXPECT_EQ(nlohmann::json::parse(EventJson(e))["text"].get<std::string>(), "caf\xc3\xa9");
}

// Issue 11, cosmetic: `watch` printed 1e300 with 300 digits (%f). A value too wide for its column
// is printed in exponent form, and the row keeps its columns.
TEST(CtlOutput, WatchRowsKeepTheirColumnsForHugeValues) {
  client::State s;
  s.id = "v1";
  s.nq = 3;
  s.x = {1e300, -2.5, 0.1, 3.0, 0.5};
  s.t = 12.5;
  s.tau = -1e300;
  s.energy = 1e300;
  client::InstanceInfo info;
  info.model = "viscous";
  const std::string row = WatchRow(s, info);
  EXPECT_EQ(row.size(), WatchHeader().size() + 1) << row;  // + the newline
  EXPECT_NE(row.find("1e+300"), std::string::npos) << row;
  EXPECT_NE(row.find("-1e+300"), std::string::npos) << row;
  s.x[0] = 1.5;
  s.tau = 0.25;
  s.energy = 2.0;
  EXPECT_NE(WatchRow(s, info).find("    1.500"), std::string::npos)
      << WatchRow(s, info);  // unchanged when it fits
}

// Issue 13: `list` cut its SERVER column at 16 characters, and a default server name
// ("sleighd-<host>-<pid>") is longer: every column keeps its place for ids and names of any
// length the wire allows.
TEST(CtlOutput, InstanceTableColumnsFitTheLongestIdAndServer) {
  client::InstanceInfo a, b;
  a.id = "v1";
  a.model = "viscous";
  a.server = "sleighd-buildhost-123456";  // 24 characters
  b.id = std::string(63, 'x');
  b.model = "chaplygin";
  b.server = std::string(31, 's');
  b.params = {{"m", 1.0}};
  const std::string table = InstanceTable({a, b});
  std::vector<std::string> lines;
  for (size_t start = 0, end; (end = table.find('\n', start)) != std::string::npos; start = end + 1)
    lines.push_back(table.substr(start, end - start));
  ASSERT_EQ(lines.size(), 3u) << table;
  // MODEL starts after the widest id, MODE after the widest server, on every line.
  const size_t model = 63 + 1, mode = model + 15 + 31 + 1;
  EXPECT_EQ(lines[0].substr(model, 5), "MODEL") << table;
  EXPECT_EQ(lines[1].substr(model, 7), "viscous") << table;
  EXPECT_EQ(lines[2].substr(model, 9), "chaplygin") << table;
  EXPECT_EQ(lines[0].substr(model + 15, 6), "SERVER") << table;
  EXPECT_EQ(lines[1].substr(model + 15, 24), a.server) << table;
  EXPECT_EQ(lines[2].substr(model + 15, 31), b.server) << table;
  EXPECT_EQ(lines[0].substr(mode, 4), "MODE") << table;
  EXPECT_EQ(lines[1][mode - 1], ' ') << table;
  EXPECT_NE(lines[2].find("m=1"), std::string::npos) << table;
}

}  // namespace
}  // namespace sleigh::ctl
