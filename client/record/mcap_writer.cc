#include "sleigh/record/mcap_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "bytes.h"
#include "compression.h"
#include "crc32.h"

namespace sleigh::record {

// ---------------------------------------------------------------------------------------------
// FileSink

FileSink::FileSink(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open '" + path + "': " + std::strerror(errno));
}

FileSink::~FileSink() {
  if (fd_ >= 0) ::close(fd_);
}

void FileSink::Write(const uint8_t* data, size_t size) {
  if (fd_ < 0) throw std::runtime_error("cannot write '" + path_ + "': closed");
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : ENOSPC;  // a write of 0 bytes to a regular file: no room
      throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(e));
    }
    done += static_cast<size_t>(n);
  }
}

void FileSink::Close() {
  if (fd_ < 0) return;
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0) throw std::runtime_error("cannot close '" + path_ + "': " + std::strerror(errno));
}

// ---------------------------------------------------------------------------------------------
// Names

const char* CompressionName(Compression c) {
  switch (c) {
    case Compression::kNone:
      return "";
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
  }
  return "";
}

Compression ParseCompression(const std::string& text) {
  if (text == "none") return Compression::kNone;
  if (text == "zstd") return Compression::kZstd;
  if (text == "lz4") return Compression::kLz4;
  throw std::invalid_argument("compression '" + text + "': expected none, zstd or lz4");
}

// ---------------------------------------------------------------------------------------------
// McapWriter

namespace {

// Message record: channel_id u16, sequence u32, log_time u64, publish_time u64, then the data.
constexpr size_t kMessageFields = 2 + 4 + 8 + 8;
constexpr size_t kRecordPrefix = 1 + 8;  // opcode, content length

}  // namespace

McapWriter::McapWriter(Sink& sink, WriterOptions options)
    : sink_(sink), options_(std::move(options)) {
  std::vector<uint8_t> b(std::begin(kMagic), std::end(kMagic));
  ByteWriter w(&b);
  w.U8(op::kHeader);
  const size_t len = w.Mark64();
  w.String(options_.profile);
  w.String(options_.library);
  w.Patch64(len);
  Emit(b);
}

void McapWriter::Emit(const std::vector<uint8_t>& bytes) {
  if (closed_) throw std::logic_error("MCAP writer used after Close or after a failed write");
  try {
    sink_.Write(bytes.data(), bytes.size());
  } catch (...) {
    closed_ = true;  // the file ends at its last complete record; nothing more may be appended
    throw;
  }
  crc_ = Crc32(crc_, bytes.data(), bytes.size());
  stats_.bytes += bytes.size();
}

uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                               const std::string& data) {
  if (schemas_.size() >= 0xFFFF) throw std::length_error("too many MCAP schemas");
  const auto id = static_cast<uint16_t>(schemas_.size() + 1);
  std::vector<uint8_t> b;
  ByteWriter w(&b);
  w.U8(op::kSchema);
  const size_t len = w.Mark64();
  w.U16(id);
  w.String(name);
  w.String(encoding);
  w.String(data);  // uint32 length-prefixed bytes: the same layout as a String
  w.Patch64(len);
  Emit(b);
  schemas_.push_back(std::move(b));
  return id;
}

uint16_t McapWriter::AddChannel(uint16_t schema_id, const std::string& topic,
                                const std::string& message_encoding, const Metadata& metadata) {
  if (schema_id > schemas_.size())
    throw std::invalid_argument("MCAP channel '" + topic + "': unknown schema id");
  if (channels_.size() >= 0xFFFF) throw std::length_error("too many MCAP channels");
  const auto id = static_cast<uint16_t>(channels_.size() + 1);
  std::vector<uint8_t> b;
  ByteWriter w(&b);
  w.U8(op::kChannel);
  const size_t len = w.Mark64();
  w.U16(id);
  w.U16(schema_id);
  w.String(topic);
  w.String(message_encoding);
  const size_t map = w.Mark32();
  for (const auto& [k, v] : metadata) {
    w.String(k);
    w.String(v);
  }
  w.Patch32(map);
  w.Patch64(len);
  Emit(b);
  channels_.push_back(std::move(b));
  return id;
}

void McapWriter::Write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time,
                       const uint8_t* data, size_t size, uint32_t sequence) {
  if (closed_) throw std::logic_error("MCAP writer used after Close or after a failed write");
  if (channel_id == 0 || channel_id > channels_.size())
    throw std::invalid_argument("MCAP message on an unknown channel");
  const size_t record = kRecordPrefix + kMessageFields + size;
  if (chunk_messages_ > 0 && (log_time >= chunk_start_ + options_.chunk_period_ns ||
                              records_.size() + record > options_.chunk_bytes))
    FlushChunk();
  if (chunk_messages_ == 0) chunk_start_ = chunk_end_ = log_time;
  const uint64_t offset = records_.size();
  ByteWriter w(&records_);
  w.U8(op::kMessage);
  w.U64(kMessageFields + size);
  w.U16(channel_id);
  w.U32(sequence);
  w.U64(log_time);
  w.U64(publish_time);
  w.Raw(data, size);
  index_[channel_id].emplace_back(log_time, offset);
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  ++chunk_messages_;
  ++chunk_per_channel_[channel_id];
  stats_.pending = chunk_messages_;
}

void McapWriter::Tick(uint64_t now) {
  if (chunk_messages_ > 0 && now >= chunk_start_ + options_.chunk_period_ns) FlushChunk();
}

void McapWriter::FlushChunk() {
  if (chunk_messages_ == 0) return;
  const uint32_t crc = Crc32(0, records_.data(), records_.size());
  std::vector<uint8_t> compressed;
  if (options_.compression != Compression::kNone)
    compressed = Compress(options_.compression, records_.data(), records_.size());
  const std::vector<uint8_t>& payload =
      options_.compression == Compression::kNone ? records_ : compressed;

  ChunkIndex ci{};
  ci.start_time = chunk_start_;
  ci.end_time = chunk_end_;
  ci.offset = stats_.bytes;
  ci.compressed_size = payload.size();
  ci.uncompressed_size = records_.size();

  scratch_.clear();
  ByteWriter w(&scratch_);
  w.U8(op::kChunk);
  const size_t len = w.Mark64();
  w.U64(chunk_start_);
  w.U64(chunk_end_);
  w.U64(records_.size());
  w.U32(crc);
  w.String(CompressionName(options_.compression));
  w.U64(payload.size());
  w.Raw(payload.data(), payload.size());
  w.Patch64(len);
  ci.length = scratch_.size();
  // One Message Index per channel in the chunk, right after it: (log_time, offset into the
  // uncompressed records) of each of its messages.
  for (const auto& [channel, entries] : index_) {
    ci.message_index_offsets[channel] = ci.offset + scratch_.size();
    w.U8(op::kMessageIndex);
    const size_t ilen = w.Mark64();
    w.U16(channel);
    const size_t arr = w.Mark32();
    for (const auto& [t, off] : entries) {
      w.U64(t);
      w.U64(off);
    }
    w.Patch32(arr);
    w.Patch64(ilen);
  }
  ci.message_index_length = scratch_.size() - ci.length;
  Emit(scratch_);  // the chunk and its indexes in one write

  if (stats_.messages == 0 || chunk_start_ < first_time_) first_time_ = chunk_start_;
  last_time_ = std::max(last_time_, chunk_end_);
  stats_.messages += chunk_messages_;
  for (const auto& [channel, n] : chunk_per_channel_) stats_.per_channel[channel] += n;
  ++stats_.chunks;
  stats_.pending = 0;
  chunk_indexes_.push_back(std::move(ci));
  records_.clear();
  index_.clear();
  chunk_per_channel_.clear();
  chunk_messages_ = 0;
}

void McapWriter::Close() {
  FlushChunk();
  {
    std::vector<uint8_t> b;
    ByteWriter w(&b);
    w.U8(op::kDataEnd);
    w.U64(4);
    w.U32(crc_);  // every byte from the start of the file up to this record
    Emit(b);
  }
  const uint64_t summary_start = stats_.bytes;
  std::vector<uint8_t> s;
  ByteWriter w(&s);
  struct Group {
    uint8_t opcode;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](uint8_t opcode, auto&& write_records) {
    const uint64_t start = summary_start + s.size();
    write_records();
    const uint64_t length = summary_start + s.size() - start;
    if (length > 0) groups.push_back({opcode, start, length});
  };
  group(op::kSchema, [&] {
    for (const auto& r : schemas_) w.Raw(r.data(), r.size());
  });
  group(op::kChannel, [&] {
    for (const auto& r : channels_) w.Raw(r.data(), r.size());
  });
  group(op::kStatistics, [&] {
    w.U8(op::kStatistics);
    const size_t len = w.Mark64();
    w.U64(stats_.messages);
    w.U16(static_cast<uint16_t>(schemas_.size()));
    w.U32(static_cast<uint32_t>(channels_.size()));
    w.U32(0);  // attachments
    w.U32(0);  // metadata
    w.U32(stats_.chunks);
    w.U64(stats_.messages > 0 ? first_time_ : 0);
    w.U64(stats_.messages > 0 ? last_time_ : 0);
    const size_t map = w.Mark32();
    for (const auto& [channel, n] : stats_.per_channel) {
      w.U16(channel);
      w.U64(n);
    }
    w.Patch32(map);
    w.Patch64(len);
  });
  group(op::kChunkIndex, [&] {
    for (const ChunkIndex& ci : chunk_indexes_) {
      w.U8(op::kChunkIndex);
      const size_t len = w.Mark64();
      w.U64(ci.start_time);
      w.U64(ci.end_time);
      w.U64(ci.offset);
      w.U64(ci.length);
      const size_t map = w.Mark32();
      for (const auto& [channel, off] : ci.message_index_offsets) {
        w.U16(channel);
        w.U64(off);
      }
      w.Patch32(map);
      w.U64(ci.message_index_length);
      w.String(CompressionName(options_.compression));
      w.U64(ci.compressed_size);
      w.U64(ci.uncompressed_size);
      w.Patch64(len);
    }
  });
  const uint64_t summary_offset_start = summary_start + s.size();
  for (const Group& g : groups) {
    w.U8(op::kSummaryOffset);
    w.U64(1 + 8 + 8);
    w.U8(g.opcode);
    w.U64(g.start);
    w.U64(g.length);
  }
  w.U8(op::kFooter);
  w.U64(8 + 8 + 4);
  w.U64(groups.empty() ? 0 : summary_start);
  w.U64(groups.empty() ? 0 : summary_offset_start);
  // From the start of the summary up to and including summary_offset_start.
  w.U32(Crc32(0, s.data(), s.size()));
  w.Raw(kMagic, sizeof kMagic);
  Emit(s);
  closed_ = true;
}

}  // namespace sleigh::record
