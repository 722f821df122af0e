// The lockstep barrier's bookkeeping: who is waited for, what counts as an answer, when a silent
// controller is dropped.
#include <gtest/gtest.h>

#include "sleigh/server/barrier.h"

namespace sleigh::server {
namespace {

using Ids = std::vector<std::string>;

TEST(Barrier, EmptyIsCompleteAndEveryEntryMustAnswerTheCurrentTick) {
  Barrier b;
  EXPECT_TRUE(b.Complete(7));
  EXPECT_TRUE(b.Register("b", 0.0));
  EXPECT_TRUE(b.Register("a", 0.0));
  EXPECT_FALSE(b.Register("a", 1.0));  // once per instance
  EXPECT_EQ(b.size(), 2u);
  EXPECT_FALSE(b.Complete(7));
  b.Answer("a", 7, 7, 0.1);
  EXPECT_EQ(b.Unanswered(7), Ids{"b"});
  b.Answer("b", 6, 7, 0.1);  // a stale answer does not count
  EXPECT_FALSE(b.Complete(7));
  b.Answer("b", 7, 7, 0.1);
  EXPECT_TRUE(b.Complete(7));
  EXPECT_FALSE(b.Complete(8));                  // the next tick needs new answers
  EXPECT_EQ(b.Unanswered(8), (Ids{"a", "b"}));  // in id order
  b.Answer("a", 9, 8, 0.1);  // a seq from the future (another run) answers nothing
  EXPECT_EQ(b.Unanswered(8), (Ids{"a", "b"}));
  b.Answer("c", 8, 8, 0.1);  // not registered: ignored
  EXPECT_EQ(b.size(), 2u);
}

TEST(Barrier, AnswersZeroNameNoStateAndCountOnlyBeforeTheFirstTick) {
  Barrier b;
  b.Register("a", 0.0);
  b.Answer("a", 0, 0, 0.0);
  EXPECT_TRUE(b.Complete(0));
  b.Answer("a", 0, 3, 0.0);
  EXPECT_FALSE(b.Complete(3));
  Barrier fresh;
  fresh.Register("a", 0.0);
  EXPECT_FALSE(fresh.Complete(0));  // registered, nothing sent yet
}

TEST(Barrier, AnEntryWaitingLongerThanTheTimeoutIsDroppedAndOnlyThatOne) {
  Barrier b;
  b.Register("a", 0.0);
  b.Register("b", 0.0);
  b.Answer("a", 0, 0, 0.5);
  EXPECT_TRUE(b.Expire(0, 10.0, 0.0).empty());  // timeout 0: never
  EXPECT_TRUE(b.Expire(0, 1.9, 2.0).empty());   // b waited 1.9 s < 2 s
  EXPECT_EQ(b.Expire(0, 2.1, 2.0), Ids{"b"});   // a answered: kept however long ago
  EXPECT_FALSE(b.Registered("b"));
  EXPECT_TRUE(b.Complete(0));
  // After a tick the wait counts from the tick.
  b.Restart(5.0);
  EXPECT_TRUE(b.Expire(1, 6.9, 2.0).empty());
  EXPECT_EQ(b.Expire(1, 7.1, 2.0), Ids{"a"});
}

TEST(Barrier, UnregisterRemovesTheEntry) {
  Barrier b;
  b.Register("a", 0.0);
  EXPECT_TRUE(b.Unregister("a"));
  EXPECT_FALSE(b.Unregister("a"));
  EXPECT_TRUE(b.empty());
  EXPECT_TRUE(b.Complete(4));
}

}  // namespace
}  // namespace sleigh::server
