// The DDS adapter's translation of requests into core commands (no DDS entities: plain samples).
#include <gtest/gtest.h>

#include <cstring>

#include "sleigh/server/dds/translate.h"

namespace sleigh::server::dds {
namespace {

// A name given twice in a spawn's init is a BAD_REQUEST whose message says which list.
TEST(Translate, DuplicateNamesSayWhichList) {
  sleigh_NamedValue twice[2]{};
  std::strcpy(twice[0].name, "u");
  std::strcpy(twice[1].name, "u");
  sleigh_Request r{};
  r.seq = 3;
  r.body._d = sleigh_OP_SPAWN;
  std::strcpy(r.body._u.spawn.model, "viscous");
  r.body._u.spawn.init = {2, 2, twice, false};
  Envelope e = FromWire(r);
  ASSERT_TRUE(e.origin);
  EXPECT_EQ(e.origin->seq, 3u);
  const auto* invalid = std::get_if<InvalidCommand>(&e.command);
  ASSERT_NE(invalid, nullptr);
  EXPECT_EQ(invalid->code, ErrorCode::kBadRequest);
  EXPECT_EQ(invalid->message, "init.u: given twice");

  r.body._u.spawn.init = {};
  r.body._u.spawn.params = {2, 2, twice, false};
  e = FromWire(r);
  ASSERT_NE(std::get_if<InvalidCommand>(&e.command), nullptr);
  EXPECT_EQ(std::get<InvalidCommand>(e.command).message, "params.u: given twice");

  r.body._d = sleigh_OP_SET_PARAMS;
  r.body._u.set_params = {};
  r.body._u.set_params.params = {2, 2, twice, false};
  EXPECT_EQ(std::get<InvalidCommand>(FromWire(r).command).message, "params.u: given twice");
}

}  // namespace
}  // namespace sleigh::server::dds
