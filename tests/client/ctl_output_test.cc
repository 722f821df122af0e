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

}  // namespace
}  // namespace sleigh::ctl
