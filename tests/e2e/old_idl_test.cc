// A client built from an older IDL against a live sleighd: its request sample ends before the
// body union. Until Op had a member-less case 0 (OP_NONE), libddsc 0.10.2 aborted sleighd while
// reading it (tests/fuzz/README.md, finding 2). Now the server answers BAD_REQUEST naming why,
// says so on sleigh/events, and its fleet keeps stepping.
#include <gtest/gtest.h>

#include "e2e_support.h"

namespace sleigh::testing {
namespace {

using namespace std::chrono_literals;

TEST(OldIdl, ARequestWithoutItsBodyIsRefusedAndTheServerLives) {
  Sleighd server(R"({"name": "e2e", "fleet": [{"id": "a", "model": "viscous"}]})");
  client::Client client(TestClientOptions());
  auto events = client.SubscribeEvents();
  const RunResult writer =
      testing::Run({Bin("sleigh-test-old-request-writer"), std::to_string(TestDomain())});
  ASSERT_EQ(writer.status, 0) << writer.out << writer.err;

  const auto refused = NextWhere<client::Event>(*events, [](const client::Event& e) {
    return e.kind == client::EventKind::kCommandRejected &&
           e.code == client::ErrorCode::kBadRequest;
  });
  ASSERT_TRUE(refused) << "no BAD_REQUEST event for the body-less request";
  EXPECT_NE(refused->text.find("no body"), std::string::npos) << refused->text;

  EXPECT_TRUE(server.process().running()) << server.process().err();
  // It still serves: a request is answered and the fleet steps on.
  EXPECT_EQ(client.List().size(), 1u);
  auto states = client.SubscribeState("a", 8);
  const auto first = NextWhere<client::State>(*states, [](const client::State&) { return true; });
  ASSERT_TRUE(first);
  EXPECT_TRUE(
      NextWhere<client::State>(*states, [&](const client::State& s) { return s.t > first->t; }));
}

}  // namespace
}  // namespace sleigh::testing
