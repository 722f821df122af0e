// Every topic type read, through Cyclone's own deserializer (tests/fuzz/cdr_sample.h), from a
// sample that ends after each of its members in turn: what a writer built from an older IDL (or
// a forged one) sends. libddsc 0.10.2 fills the missing members with their defaults and aborts
// the process on the default of a delimited (@appendable) member or on a struct union case 0
// (tests/fuzz/README.md, finding 2): the rules of idl/sleigh.idl's header keep every such sample
// readable. An abort here fails the test binary; a sample that reads must also free cleanly.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "cdr_sample.h"
#include "wire_topics.h"

namespace sleigh::fuzz {
namespace {

// XCDR2, little endian: 4-byte encapsulation header, then the payload; an appendable type's
// payload starts with its DHEADER (the byte length of the members that follow).
constexpr size_t kHeader = 4;

TEST(ShortSamples, EveryTopicTypeReadsFromEveryPrefixOfItsMembers) {
  int delimited_topics = 0;
  for (const WireTopic& topic : kWireTopics) {
    const CdrType type(topic.desc);
    std::vector<uint64_t> storage(topic.desc->m_size / 8 + 1);
    void* sample = storage.data();
    std::memset(sample, 0, topic.desc->m_size);
    const std::vector<uint8_t> full = type.Write(sample, 2);
    ASSERT_GT(full.size(), kHeader + 4) << topic.name;
    uint32_t dheader = 0;
    std::memcpy(&dheader, full.data() + kHeader, 4);
    const bool delimited = dheader == full.size() - kHeader - 4;  // @final types have none
    if (!delimited) continue;
    ++delimited_topics;
    int read = 0;
    for (uint32_t cut = 0; cut <= dheader; ++cut) {
      std::vector<uint8_t> bytes(full.begin(), full.begin() + kHeader + 4 + cut);
      std::memcpy(bytes.data() + kHeader, &cut, 4);
      bytes[3] = 0;  // no padding
      std::vector<uint64_t> out(topic.desc->m_size / 8 + 1);
      if (type.Read(bytes.data(), bytes.size(), out.data())) {
        type.Free(out.data());
        ++read;
      }
    }
    // At least the empty prefix (every member missing) and the whole sample read.
    EXPECT_GE(read, 2) << topic.name;
  }
  // request, goal, instances, reply, events, controller, servers (state, torque, clock: @final)
  EXPECT_EQ(delimited_topics, 7);
}

}  // namespace
}  // namespace sleigh::fuzz
