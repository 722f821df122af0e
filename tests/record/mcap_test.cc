// The MCAP writer and reader against each other and against the specification's layout: chunking
// by size and by age (a fake clock), indexes and summary offsets that point at the records they
// name, the CRCs, every prefix of a file as a killed writer leaves it, compression, sink failures.
// (The official TypeScript reader reads real recordings in record_e2e_test.cc.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "bytes.h"
#include "crc32.h"
#include "sleigh/record/mcap_reader.h"
#include "sleigh/record/mcap_writer.h"

namespace sleigh::record {
namespace {

constexpr uint64_t kMs = 1'000'000;  // [ns]
constexpr uint64_t kT0 = 1'700'000'000'000'000'000ull;

class MemorySink : public Sink {
 public:
  void Write(const uint8_t* data, size_t size) override {
    if (fail_after_ >= 0 && bytes.size() + size > static_cast<size_t>(fail_after_))
      throw std::runtime_error("cannot write 'memory': No space left on device");
    bytes.insert(bytes.end(), data, data + size);
    ++writes;
  }
  std::vector<uint8_t> bytes;
  int writes = 0;
  long fail_after_ = -1;
};

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/" + name + "-" + std::to_string(::getpid()) + ".mcap";
}

void Save(const std::string& path, const std::vector<uint8_t>& bytes, size_t size) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(size));
}

struct Written {
  uint16_t channel;
  uint64_t log_time;
  std::vector<uint8_t> data;
};

// Two channels, `n` messages 1 ms apart of 20..83 bytes, alternating channels.
std::vector<Written> Messages(int n) {
  std::vector<Written> out;
  for (int i = 0; i < n; ++i) {
    std::vector<uint8_t> d(20 + (i * 7) % 64);
    for (size_t k = 0; k < d.size(); ++k) d[k] = static_cast<uint8_t>(i * 31 + k);
    out.push_back({static_cast<uint16_t>(1 + i % 2), kT0 + i * kMs, d});
  }
  return out;
}

std::vector<uint8_t> Record(const std::vector<Written>& messages, WriterOptions options,
                            bool close = true) {
  MemorySink sink;
  McapWriter w(sink, options);
  const uint16_t s =
      w.AddSchema("sleigh::State", "omgidl", "module sleigh { struct State { double t; }; };");
  EXPECT_EQ(w.AddChannel(s, "sleigh/state", "cdr", {{"qos", "best-effort"}}), 1);
  EXPECT_EQ(w.AddChannel(s, "sleigh/clock", "cdr"), 2);
  for (const Written& m : messages)
    w.Write(m.channel, m.log_time, m.log_time - 5, m.data.data(), m.data.size());
  if (close) w.Close();
  return sink.bytes;
}

std::vector<Written> ReadAll(const std::string& path, bool* complete = nullptr) {
  McapReader r(path);
  std::vector<Written> out;
  while (auto m = r.Next()) {
    EXPECT_EQ(m->publish_time, m->log_time - 5);
    out.push_back({m->channel_id, m->log_time, std::vector<uint8_t>(m->data, m->data + m->size)});
  }
  if (complete) *complete = r.complete();
  return out;
}

uint64_t U64At(const std::vector<uint8_t>& b, size_t at) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(b.at(at + i)) << (8 * i);
  return v;
}

// Where the DataEnd record is: after the last chunk and its message indexes.
size_t DataEndOffset(const std::vector<uint8_t>& b, const McapSummary& s) {
  size_t at = s.chunks.back().offset + s.chunks.back().length;
  while (b.at(at) == op::kMessageIndex) at += 9 + U64At(b, at + 1);
  return at;
}

TEST(Crc32, CheckValueOfTheIsoHdlcCrc) {
  const char* s = "123456789";
  EXPECT_EQ(Crc32(0, reinterpret_cast<const uint8_t*>(s), 9), 0xCBF43926u);
  // Incremental: the CRC of a then b from the CRC of a.
  EXPECT_EQ(Crc32(Crc32(0, reinterpret_cast<const uint8_t*>(s), 4),
                  reinterpret_cast<const uint8_t*>(s) + 4, 5),
            0xCBF43926u);
}

TEST(McapWriter, StartsWithMagicAndHeaderAtOnce) {
  MemorySink sink;
  McapWriter w(sink, {});
  ASSERT_GE(sink.bytes.size(), 8u + 9u);
  EXPECT_EQ(std::memcmp(sink.bytes.data(), kMagic, 8), 0);
  EXPECT_EQ(sink.bytes[8], op::kHeader);
}

TEST(McapWriter, RoundTripsEveryMessageInOrder) {
  const auto messages = Messages(500);
  const auto bytes = Record(messages, {});
  const std::string path = TempPath("roundtrip");
  Save(path, bytes, bytes.size());
  McapReader r(path);
  std::vector<Written> read;
  while (auto m = r.Next())
    read.push_back({m->channel_id, m->log_time, std::vector<uint8_t>(m->data, m->data + m->size)});
  EXPECT_FALSE(r.truncated());
  EXPECT_TRUE(r.complete());
  ASSERT_EQ(read.size(), messages.size());
  for (size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].channel, messages[i].channel);
    EXPECT_EQ(read[i].log_time, messages[i].log_time);
    EXPECT_EQ(read[i].data, messages[i].data);
  }
  ASSERT_EQ(r.channels().size(), 2u);
  EXPECT_EQ(r.channels().at(1).topic, "sleigh/state");
  EXPECT_EQ(r.channels().at(1).metadata.at("qos"), "best-effort");
  EXPECT_EQ(r.schemas().at(1).name, "sleigh::State");
  EXPECT_EQ(r.schemas().at(1).encoding, "omgidl");
  std::remove(path.c_str());
}

TEST(McapWriter, ClosesChunksBySizeAndByAgeOnTheFakeClock) {
  WriterOptions o;
  o.chunk_bytes = 1000;
  o.chunk_period_ns = 1000 * kMs;
  MemorySink sink;
  McapWriter w(sink, o);
  const uint16_t s = w.AddSchema("T", "omgidl", "");
  const uint16_t c = w.AddChannel(s, "t", "cdr");
  const std::vector<uint8_t> d(100);  // a 131-byte record
  for (int i = 0; i < 7; ++i) w.Write(c, kT0 + i * kMs, kT0, d.data(), d.size());
  EXPECT_EQ(w.stats().chunks, 0u);  // 7 x 131 = 917 bytes: still open
  EXPECT_EQ(w.stats().messages, 0u);
  EXPECT_EQ(w.stats().pending, 7u);
  w.Write(c, kT0 + 8 * kMs, kT0, d.data(), d.size());  // would pass 1000 bytes: the 7 go first
  EXPECT_EQ(w.stats().chunks, 1u);
  EXPECT_EQ(w.stats().messages, 7u);
  w.Tick(kT0 + 8 * kMs + 999 * kMs);  // the open chunk's first message is 999 ms old
  EXPECT_EQ(w.stats().chunks, 1u);
  const int writes = sink.writes;
  w.Tick(kT0 + 8 * kMs + 1000 * kMs);  // now 1000 ms: written, in one write with its index
  EXPECT_EQ(w.stats().chunks, 2u);
  EXPECT_EQ(w.stats().messages, 8u);
  EXPECT_EQ(w.stats().per_channel.at(c), 8u);
  EXPECT_EQ(sink.writes, writes + 1);
  // A message that is itself past the age limit of the open chunk starts a new one.
  w.Write(c, kT0 + 2000 * kMs, kT0, d.data(), d.size());
  w.Write(c, kT0 + 3000 * kMs, kT0, d.data(), d.size());
  EXPECT_EQ(w.stats().chunks, 3u);
  w.Close();
  EXPECT_EQ(w.stats().chunks, 4u);
  EXPECT_EQ(w.stats().bytes, sink.bytes.size());
  EXPECT_THROW(w.Write(c, kT0 + 4000 * kMs, kT0, d.data(), d.size()), std::logic_error);
}

// The summary names what the data section holds: offsets land on the records they point to.
TEST(McapWriter, SummaryIndexesPointAtTheirRecordsAndTheCrcsHold) {
  WriterOptions o;
  o.chunk_bytes = 4000;
  const auto messages = Messages(300);
  const auto b = Record(messages, o);
  const std::string path = TempPath("summary");
  Save(path, b, b.size());
  const auto summary = ReadSummary(path);
  ASSERT_TRUE(summary.has_value());
  EXPECT_TRUE(summary->crc_ok);
  EXPECT_EQ(summary->message_count, 300u);
  EXPECT_EQ(summary->per_channel.at(1), 150u);
  EXPECT_EQ(summary->per_channel.at(2), 150u);
  EXPECT_EQ(summary->start_time, kT0);
  EXPECT_EQ(summary->end_time, kT0 + 299 * kMs);
  ASSERT_EQ(summary->channels.size(), 2u);
  ASSERT_GT(summary->chunks.size(), 3u);
  EXPECT_EQ(summary->chunk_count, summary->chunks.size());
  uint64_t previous_end = 0;
  for (const McapChunkInfo& ci : summary->chunks) {
    ASSERT_LT(ci.offset, b.size());
    EXPECT_EQ(b[ci.offset], op::kChunk);
    EXPECT_EQ(U64At(b, ci.offset + 1) + 9, ci.length);
    EXPECT_GE(ci.start_time, previous_end);
    previous_end = ci.end_time;
    ASSERT_EQ(ci.message_index_offsets.size(), 2u);
    for (const auto& [channel, off] : ci.message_index_offsets) {
      EXPECT_EQ(b.at(off), op::kMessageIndex);
      EXPECT_EQ(b.at(off + 9) | b.at(off + 10) << 8, channel);
    }
  }
  // DataEnd's CRC covers every byte before it.
  const size_t data_end = DataEndOffset(b, *summary);
  ASSERT_EQ(b[data_end], op::kDataEnd);
  uint32_t stored;
  std::memcpy(&stored, &b[data_end + 9], 4);
  EXPECT_EQ(stored, Crc32(0, b.data(), data_end));
  // And it ends with the magic.
  EXPECT_EQ(std::memcmp(b.data() + b.size() - 8, kMagic, 8), 0);
  std::remove(path.c_str());
}

// A writer killed at any byte leaves a file that reads up to its last complete chunk.
TEST(McapWriter, EveryPrefixReadsUpToItsLastCompleteChunk) {
  WriterOptions o;
  o.chunk_bytes = 1500;
  const auto messages = Messages(120);
  const auto b = Record(messages, o);
  const auto summary = [&] {
    const std::string p = TempPath("prefix-summary");
    Save(p, b, b.size());
    auto s = ReadSummary(p);
    std::remove(p.c_str());
    return *s;
  }();
  const std::string path = TempPath("prefix");
  size_t checked = 0;
  for (size_t cut = 8; cut < b.size();
       cut += 23) {  // 23: prime, so cuts land everywhere in records
    Save(path, b, cut);
    size_t in_complete_chunks = 0;  // messages of the chunks that end before the cut
    for (const McapChunkInfo& ci : summary.chunks)
      if (ci.offset + ci.length <= cut) {
        // messages whose log time lies in the chunk's span (1 ms apart, distinct times)
        in_complete_chunks += (ci.end_time - ci.start_time) / kMs + 1;
      }
    bool complete = true;
    const auto read = ReadAll(path, &complete);
    // Complete once the data section's end is in; the summary after it is not needed to read.
    EXPECT_EQ(complete, cut >= DataEndOffset(b, summary) + 13) << "cut at " << cut;
    ASSERT_EQ(read.size(), in_complete_chunks) << "cut at " << cut;
    for (size_t i = 0; i < read.size(); ++i) ASSERT_EQ(read[i].data, messages[i].data);
    EXPECT_FALSE(ReadSummary(path).has_value()) << "cut at " << cut;
    ++checked;
  }
  EXPECT_GT(checked, 200u);
  std::remove(path.c_str());
}

TEST(McapWriter, ZstdAndLz4ChunksRoundTrip) {
  for (Compression c : {Compression::kZstd, Compression::kLz4}) {
    WriterOptions o;
    o.compression = c;
    o.chunk_bytes = 3000;
    const auto messages = Messages(400);
    const auto b = Record(messages, o);
    const std::string path = TempPath(CompressionName(c));
    Save(path, b, b.size());
    const auto read = ReadAll(path);
    ASSERT_EQ(read.size(), messages.size()) << CompressionName(c);
    for (size_t i = 0; i < read.size(); ++i) ASSERT_EQ(read[i].data, messages[i].data);
    const auto s = ReadSummary(path);
    ASSERT_TRUE(s.has_value());
    for (const McapChunkInfo& ci : s->chunks) {
      EXPECT_EQ(ci.compression, CompressionName(c));
      EXPECT_LT(ci.compressed_size, ci.uncompressed_size);
    }
    std::remove(path.c_str());
  }
}

TEST(McapReader, ACorruptChunkIsAnErrorNotSilence) {
  const auto messages = Messages(50);
  auto b = Record(messages, {});
  const std::string path = TempPath("corrupt");
  Save(path, b, b.size());
  const auto s = ReadSummary(path);
  ASSERT_TRUE(s && !s->chunks.empty());
  b[s->chunks[0].offset + s->chunks[0].length - 10] ^= 0x40;  // a byte of a message's data
  Save(path, b, b.size());
  McapReader r(path);
  EXPECT_THROW(
      {
        while (r.Next()) {
        }
      },
      std::runtime_error);
  std::remove(path.c_str());
}

TEST(McapReader, RefusesAFileThatIsNotMcap) {
  const std::string path = TempPath("not-mcap");
  Save(path, std::vector<uint8_t>{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'}, 11);
  EXPECT_THROW(McapReader r(path), std::runtime_error);
  std::remove(path.c_str());
}

TEST(McapWriter, AFailedWriteIsThrownAndEndsTheFileAtItsLastCompleteChunk) {
  WriterOptions o;
  o.chunk_bytes = 600;
  MemorySink sink;
  McapWriter w(sink, o);
  const uint16_t c = w.AddChannel(w.AddSchema("T", "omgidl", ""), "t", "cdr");
  const std::vector<uint8_t> d(100);
  for (int i = 0; i < 5; ++i) w.Write(c, kT0 + i, kT0, d.data(), d.size());
  const size_t good = sink.bytes.size();
  sink.fail_after_ = static_cast<long>(good) + 10;  // the disk fills
  EXPECT_THROW(
      {
        for (int i = 5; i < 20; ++i) w.Write(c, kT0 + i, kT0, d.data(), d.size());
      },
      std::runtime_error);
  EXPECT_EQ(sink.bytes.size(), good);
  EXPECT_THROW(w.Write(c, kT0 + 30, kT0, d.data(), d.size()), std::logic_error);
}

TEST(FileSink, AFullDiskFailsAtOnceWithItsReason) {
  try {
    FileSink f("/dev/full");
    McapWriter w(f, {});  // the header is written at once
    FAIL() << "no error writing /dev/full";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
}

TEST(FileSink, AnUnwritablePathFailsWithItsReason) {
  try {
    FileSink f("/nonexistent-directory/x.mcap");
    FAIL() << "opened a file in a directory that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(
        std::string(e.what()).find("cannot open '/nonexistent-directory/x.mcap': No such file"),
        std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sleigh::record
