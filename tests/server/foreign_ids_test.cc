// The other servers' ids, alone: what a catalogue entry means, the spawn race's verdict from the
// two names, which samples are another server's business. (world_servers_test.cc: the same
// rules through the World.)
#include <gtest/gtest.h>

#include "sleigh/server/foreign_ids.h"

namespace sleigh::server {
namespace {

// Issue 11, defect 4: beyond the race window the older instance keeps the id; both sides agree.
TEST(SettleRace, TheOlderInstanceKeepsTheIdBeyondTheWindow) {
  EXPECT_EQ(SettleRace("b", 1000.0, "a", 1060.0), RaceVerdict::kKeep);
  EXPECT_EQ(SettleRace("a", 1060.0, "b", 1000.0), RaceVerdict::kWithdraw);
  EXPECT_EQ(SettleRace("b", 1000.0, "a", 1000.5), RaceVerdict::kWithdraw);  // within 1 s: the names
  EXPECT_EQ(SettleRace("b", 0.0, "a", 1060.0), RaceVerdict::kWithdraw);  // unknown time: the names
}

TEST(SettleRace, TheNameThatSortsFirstKeepsTheId) {
  EXPECT_EQ(SettleRace("a", "b"), RaceVerdict::kKeep);
  EXPECT_EQ(SettleRace("b", "a"), RaceVerdict::kWithdraw);
  // Byte order, not length or case: both servers compute the same order.
  EXPECT_EQ(SettleRace("lab-10", "lab-9"), RaceVerdict::kKeep);
  EXPECT_EQ(SettleRace("lab-9", "lab-10"), RaceVerdict::kWithdraw);
  EXPECT_EQ(SettleRace("Z", "a"), RaceVerdict::kKeep);
  EXPECT_EQ(SettleRace("lab", "lab-2"), RaceVerdict::kKeep);
  // Whatever the pair, exactly one side keeps it.
  for (const auto& [x, y] :
       {std::pair{"a", "b"}, std::pair{"sleighd-h-12", "sleighd-h-3"}, std::pair{"B", "b"}})
    EXPECT_NE(SettleRace(x, y), SettleRace(y, x)) << x << " " << y;
}

TEST(ForeignIds, AnEntryOfAnotherServerHoldsTheIdUntilItLivesNowhere) {
  ForeignIds ids("b");
  EXPECT_FALSE(ids.Holds("v1"));
  EXPECT_NO_THROW(ids.RequireFree("v1"));
  EXPECT_TRUE(ids.Learn({"v1", "a"}));  // a copy here would be a race
  ASSERT_NE(ids.HolderOf("v1"), nullptr);
  EXPECT_EQ(*ids.HolderOf("v1"), "a");
  try {
    ids.RequireFree("v1");
    FAIL() << "expected DUPLICATE_ID";
  } catch (const CommandError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDuplicateId);
    EXPECT_STREQ(e.what(), "id: 'v1' is already in the fleet, on server 'a'");
  }
  EXPECT_TRUE(ids.Learn({"v1", "c"}));  // the newest entry names the holder
  EXPECT_EQ(*ids.HolderOf("v1"), "c");
  EXPECT_FALSE(ids.Learn({"v1", ""}));  // killed, or its server's lease lapsed: free again
  EXPECT_FALSE(ids.Holds("v1"));
  EXPECT_TRUE(ids.holders().empty());
}

TEST(ForeignIds, OwnEntriesAreNotForeign) {
  ForeignIds ids("b");
  EXPECT_TRUE(ids.Learn({"x", "a"}));
  EXPECT_FALSE(ids.Learn({"x", "b"}));  // our own entry: nothing learned, a's claim stays
  EXPECT_EQ(*ids.HolderOf("x"), "a");
  EXPECT_FALSE(ids.Learn({"y", "b"}));
  EXPECT_FALSE(ids.Holds("y"));
}

TEST(ForeignIds, OnlySamplesForAnInstanceThisServerLacksAreIgnored) {
  ForeignIds ids("b");
  ids.Learn({"theirs", "a"});
  EXPECT_TRUE(ids.IgnoresSample("theirs", /*here=*/false));
  EXPECT_FALSE(ids.IgnoresSample("theirs", /*here=*/true));  // a race not settled yet: ours counts
  EXPECT_FALSE(
      ids.IgnoresSample("nobody", /*here=*/false));  // no server holds it: rejected as usual
}

}  // namespace
}  // namespace sleigh::server
