// An MCAP reader, from the published specification (mcap.dev/spec): messages in file order, with
// the schemas and channels met on the way, from files written by anyone (chunked or not, zstd,
// lz4 or uncompressed chunks). Pure: no DDS.
//
// A file cut short (its writer was killed, or its disk filled) reads up to its last complete
// record: Next() ends there and truncated() says so; a chunk whose CRC does not match, or
// anything else malformed, throws std::runtime_error with the byte offset.
//
// ReadSummary() reads the footer and summary of a closed file (statistics, chunk indexes) without
// reading the data.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sleigh/record/mcap_writer.h"

namespace sleigh::record {

struct McapSchema {
  uint16_t id = 0;
  std::string name, encoding, data;
};

struct McapChannel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic, message_encoding;
  Metadata metadata;
};

struct McapMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;          // [ns]
  uint64_t publish_time = 0;      // [ns]
  const uint8_t* data = nullptr;  // valid until the next call of Next()
  size_t size = 0;
};

class McapReader {
 public:
  // Throws std::runtime_error when the file cannot be opened or does not start with MCAP's magic.
  explicit McapReader(const std::string& path);
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  // The next message, or nullopt at the end of the data section (or of a file cut short).
  std::optional<McapMessage> Next();
  // Back to the first record (replay --loop); schemas and channels already met are kept.
  void Rewind();

  const std::map<uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<uint16_t, McapChannel>& channels() const { return channels_; }
  // The channel of `topic`, or nullptr.
  const McapChannel* ChannelOf(const std::string& topic) const;
  bool truncated() const { return truncated_; }  // the file ended inside a record
  // The data section's end (DataEnd) was read: the writer closed the file. A file without it
  // was cut short, at a record boundary or (truncated()) inside one.
  bool complete() const { return complete_; }
  uint64_t good_bytes() const { return good_; }  // offset after the last complete record
  const std::string& path() const { return path_; }

 private:
  bool NextRecord(uint8_t* opcode, std::vector<uint8_t>* content);   // from the file
  void Record(uint8_t opcode, const uint8_t* content, size_t size);  // schema, channel
  bool NextInChunk(McapMessage* out);

  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t file_size_ = 0, offset_ = 0, good_ = 0;
  bool done_ = false, truncated_ = false, complete_ = false;
  std::map<uint16_t, McapSchema> schemas_;
  std::map<uint16_t, McapChannel> channels_;
  std::vector<uint8_t> record_;  // the current record read from the file
  std::vector<uint8_t> chunk_;   // the current chunk's uncompressed records
  size_t chunk_at_ = 0;
  uint64_t chunk_offset_ = 0;  // file offset of the current chunk, for messages
};

struct McapChunkInfo {
  uint64_t start_time = 0, end_time = 0;  // [ns] log times
  uint64_t offset = 0, length = 0;
  std::string compression;
  uint64_t compressed_size = 0, uncompressed_size = 0;
  std::map<uint16_t, uint64_t> message_index_offsets;
};

struct McapSummary {
  uint64_t message_count = 0;
  uint32_t chunk_count = 0;
  uint64_t start_time = 0, end_time = 0;     // [ns]
  std::map<uint16_t, uint64_t> per_channel;  // messages per channel id
  std::vector<McapChannel> channels;
  std::vector<McapChunkInfo> chunks;
  bool crc_ok = true;  // the footer's summary CRC matched (or was 0)
};

// The summary of a closed file; nullopt when it has none (cut short, or written without one).
// Throws std::runtime_error for a malformed one.
std::optional<McapSummary> ReadSummary(const std::string& path);

}  // namespace sleigh::record
