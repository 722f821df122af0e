// An MCAP writer, written from the published specification (mcap.dev/spec, format major version
// 0; the registry's "omgidl" schema and "cdr" message encodings, "zstd" and "lz4" chunk
// compression). Pure: no DDS and no clock of its own; time comes in as arguments, so tests drive
// it with a fake clock.
//
// The file it writes, in order:
//   magic, Header
//   Schema and Channel records as they are added (in the data section, outside chunks, so that a
//     file cut short still names every channel before its first message)
//   Chunk, then one Message Index per channel in it, ... (every message is in a chunk)
//   DataEnd (CRC-32 of every byte before it)
//   summary: the Schemas, the Channels, Statistics, the Chunk Indexes (grouped by opcode)
//   one Summary Offset per summary group, Footer (with the summary's CRC-32), magic
//
// Durability: a chunk goes to the sink in one write when its uncompressed records reach
// `chunk_bytes` or when its first message is `chunk_period` old (checked by every Write and by
// Tick). What a chunk holds belongs to the sink once it is written; a writer that dies loses only
// the open chunk, at most `chunk_period` of messages, and the file before it reads as MCAP up to
// its last complete chunk (without a summary). Stats() counts only messages in written chunks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace sleigh::record {

// Where the bytes go. Write takes all of `size` bytes or throws std::runtime_error that says why
// (a full disk: "No space left on device").
class Sink {
 public:
  virtual ~Sink() = default;
  virtual void Write(const uint8_t* data, size_t size) = 0;
};

// A file written with write(2) straight from the writer's buffers: once Write returns, the bytes
// belong to the kernel and survive a kill -9 of this process (not a power cut: no fsync).
class FileSink : public Sink {
 public:
  // Creates or truncates `path`; throws std::runtime_error("cannot open 'path': reason").
  explicit FileSink(const std::string& path);
  ~FileSink() override;
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  void Write(const uint8_t* data, size_t size) override;
  // close(2), reporting its error (delayed write errors show up there on some file systems).
  void Close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

enum class Compression { kNone, kZstd, kLz4 };
// "" (none), "zstd", "lz4": the chunk's compression field.
const char* CompressionName(Compression c);
// "none", "zstd", "lz4"; throws std::invalid_argument otherwise.
Compression ParseCompression(const std::string& text);

struct WriterOptions {
  Compression compression = Compression::kNone;
  size_t chunk_bytes = 4u << 20;           // close a chunk at this many uncompressed bytes
  uint64_t chunk_period_ns = 500'000'000;  // or when its first message is this old [ns]
  std::string profile;                     // "" : no well-known profile (omgidl is not ros2's)
  std::string library = "sleigh";          // free-form: who wrote the file
};

using Metadata = std::map<std::string, std::string>;

class McapWriter {
 public:
  // Writes the magic and the Header at once (so an unwritable sink fails here).
  McapWriter(Sink& sink, WriterOptions options);

  // Ids count up from 1. Each record is written at once, outside any chunk.
  uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t AddChannel(uint16_t schema_id, const std::string& topic,
                      const std::string& message_encoding, const Metadata& metadata = {});

  // One message (times in ns since the Unix epoch). Closes the open chunk first when it is old at
  // `log_time` or when this message would take it past chunk_bytes. Log times must not decrease.
  void Write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const uint8_t* data,
             size_t size, uint32_t sequence = 0);
  // Closes the open chunk if its first message is at least chunk_period old at `now` [ns]. The
  // recorder calls it whenever it wakes, so a quiet topic does not hold a chunk open.
  void Tick(uint64_t now);
  // The open chunk, its indexes, DataEnd, the summary and the footer. Nothing may follow.
  void Close();

  struct Stats {
    uint64_t messages = 0;  // in written chunks
    uint64_t pending = 0;   // in the open chunk
    uint64_t bytes = 0;     // written to the sink
    uint32_t chunks = 0;
    std::map<uint16_t, uint64_t> per_channel;  // written messages per channel id
  };
  const Stats& stats() const { return stats_; }

 private:
  struct ChunkIndex {
    uint64_t start_time, end_time, offset, length;
    std::map<uint16_t, uint64_t> message_index_offsets;
    uint64_t message_index_length;
    uint64_t compressed_size, uncompressed_size;
  };
  void Emit(const std::vector<uint8_t>& bytes);
  void FlushChunk();

  Sink& sink_;
  WriterOptions options_;
  bool closed_ = false;
  uint32_t crc_ = 0;  // running CRC-32 of everything written (the DataEnd CRC)
  Stats stats_;
  std::vector<std::vector<uint8_t>> schemas_, channels_;  // the records, again in the summary
  std::vector<ChunkIndex> chunk_indexes_;
  uint64_t first_time_ = 0, last_time_ = 0;  // over all written messages

  // The open chunk: its records, and per channel the (log_time, offset) of each message.
  std::vector<uint8_t> records_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> index_;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  uint64_t chunk_messages_ = 0;
  std::map<uint16_t, uint64_t> chunk_per_channel_;
  std::vector<uint8_t> scratch_;
};

}  // namespace sleigh::record
