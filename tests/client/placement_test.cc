// The placement rule of spawns without a named server (sleigh/client/placement.h).
#include <gtest/gtest.h>

#include <map>

#include "sleigh/client/placement.h"

namespace sleigh::client {
namespace {

TEST(Placement, FewestInstancesRelativeToCapacityFirst) {
  // b holds more instances but is the emptier one for its capacity (2/100 < 1/10).
  EXPECT_EQ(PickServer({{"a", 1, 10, 0.0}, {"b", 2, 100, 0.9}}), "b");
  EXPECT_EQ(PickServer({{"a", 0, 10, 0.5}, {"b", 1, 10, 0.0}}), "a");
}

TEST(Placement, ThenLoadThenName) {
  EXPECT_EQ(PickServer({{"a", 1, 10, 0.3}, {"b", 1, 10, 0.1}}), "b");
  EXPECT_EQ(PickServer({{"b", 1, 10, 0.1}, {"a", 1, 10, 0.1}}), "a");  // same view, same pick
  EXPECT_EQ(PickServer({{"b", 2, 20, 0.1}, {"a", 1, 10, 0.1}}), "a");  // 2/20 == 1/10 exactly
}

TEST(Placement, SpreadsSpawnsEvenly) {
  std::vector<ServerLoad> servers{{"a", 0, 100, 0.0}, {"b", 0, 100, 0.0}, {"c", 0, 100, 0.0}};
  std::map<std::string, int> placed;
  for (int i = 0; i < 6; ++i) {
    const auto pick = PickServer(servers);
    ASSERT_TRUE(pick);
    ++placed[*pick];
    for (auto& s : servers)
      if (s.name == *pick) ++s.instances;
  }
  EXPECT_EQ(placed, (std::map<std::string, int>{{"a", 2}, {"b", 2}, {"c", 2}}));
}

TEST(Placement, AFullServerOnlyWhenAllAreFull) {
  EXPECT_EQ(PickServer({{"a", 10, 10, 0.0}, {"b", 99, 100, 0.9}}), "b");
  EXPECT_EQ(PickServer({{"a", 0, 0, 0.0}, {"b", 5, 6, 0.0}}), "b");    // capacity 0 is full
  EXPECT_EQ(PickServer({{"b", 10, 10, 0.0}, {"a", 3, 3, 0.0}}), "a");  // all full: by load, name
  EXPECT_EQ(PickServer({}), std::nullopt);
}

}  // namespace
}  // namespace sleigh::client
