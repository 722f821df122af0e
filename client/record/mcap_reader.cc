#include "sleigh/record/mcap_reader.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "bytes.h"
#include "compression.h"
#include "crc32.h"

namespace sleigh::record {
namespace {

constexpr size_t kPrefix = 1 + 8;  // opcode, content length

std::string At(const std::string& path, uint64_t offset) {
  return "'" + path + "' at byte " + std::to_string(offset);
}

std::FILE* Open(const std::string& path, uint64_t* size) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw std::runtime_error("cannot open '" + path + "': " + std::strerror(errno));
  struct stat st {};
  if (fstat(fileno(f), &st) != 0) {
    std::fclose(f);
    throw std::runtime_error("cannot read '" + path + "': " + std::strerror(errno));
  }
  *size = static_cast<uint64_t>(st.st_size);
  return f;
}

void ReadAt(std::FILE* f, const std::string& path, uint64_t offset, uint8_t* out, size_t n) {
  if (std::fseek(f, static_cast<long>(offset), SEEK_SET) != 0 || std::fread(out, 1, n, f) != n)
    throw std::runtime_error("cannot read " + At(path, offset));
}

McapChannel ParseChannel(const uint8_t* content, size_t size) {
  ByteReader r(content, size, "channel");
  McapChannel c;
  c.id = r.U16();
  c.schema_id = r.U16();
  c.topic = r.String();
  c.message_encoding = r.String();
  const uint32_t n = r.U32();
  ByteReader m(r.Take(n), n, "channel metadata");
  while (m.left() > 0) {
    std::string k = m.String();
    c.metadata[std::move(k)] = m.String();
  }
  return c;
}

McapMessage ParseMessage(const uint8_t* content, size_t size) {
  ByteReader r(content, size, "message");
  McapMessage m;
  m.channel_id = r.U16();
  m.sequence = r.U32();
  m.log_time = r.U64();
  m.publish_time = r.U64();
  m.data = r.here();
  m.size = r.left();
  return m;
}

}  // namespace

McapReader::McapReader(const std::string& path) : path_(path) {
  file_ = Open(path, &file_size_);
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  uint8_t magic[sizeof kMagic];
  if (file_size_ < sizeof kMagic || std::fread(magic, 1, sizeof magic, file_) != sizeof magic ||
      std::memcmp(magic, kMagic, sizeof kMagic) != 0) {
    std::fclose(file_);
    throw std::runtime_error("'" + path + "' is not an MCAP file (no MCAP magic at its start)");
  }
  offset_ = good_ = sizeof kMagic;
}

McapReader::~McapReader() { std::fclose(file_); }

const McapChannel* McapReader::ChannelOf(const std::string& topic) const {
  for (const auto& [id, c] : channels_)
    if (c.topic == topic) return &c;
  return nullptr;
}

void McapReader::Rewind() {
  if (std::fseek(file_, static_cast<long>(sizeof kMagic), SEEK_SET) != 0)
    throw std::runtime_error("cannot rewind '" + path_ + "'");
  offset_ = good_ = sizeof kMagic;
  done_ = truncated_ = complete_ = false;
  chunk_.clear();
  chunk_at_ = 0;
}

bool McapReader::NextRecord(uint8_t* opcode, std::vector<uint8_t>* content) {
  if (offset_ + kPrefix > file_size_) {
    truncated_ = offset_ < file_size_;
    return false;
  }
  uint8_t prefix[kPrefix];
  if (std::fread(prefix, 1, kPrefix, file_) != kPrefix)
    throw std::runtime_error("cannot read " + At(path_, offset_));
  ByteReader r(prefix, kPrefix, "record");
  *opcode = r.U8();
  const uint64_t len = r.U64();
  if (len > file_size_ - offset_ - kPrefix) {  // cut short: its writer stopped in the middle
    truncated_ = true;
    return false;
  }
  content->resize(len);
  if (len > 0 && std::fread(content->data(), 1, len, file_) != len)
    throw std::runtime_error("cannot read " + At(path_, offset_));
  offset_ += kPrefix + len;
  return true;
}

void McapReader::Record(uint8_t opcode, const uint8_t* content, size_t size) {
  if (opcode == op::kSchema) {
    ByteReader r(content, size, "schema");
    McapSchema s;
    s.id = r.U16();
    s.name = r.String();
    s.encoding = r.String();
    s.data = r.String();
    if (s.id != 0) schemas_[s.id] = std::move(s);  // id 0 is invalid: ignored, as the spec says
  } else if (opcode == op::kChannel) {
    McapChannel c = ParseChannel(content, size);
    channels_[c.id] = std::move(c);
  }
}

bool McapReader::NextInChunk(McapMessage* out) {
  while (chunk_at_ < chunk_.size()) {
    ByteReader r(chunk_.data() + chunk_at_, chunk_.size() - chunk_at_, "chunk");
    if (r.left() < kPrefix)
      throw std::runtime_error("chunk " + At(path_, chunk_offset_) + ": a record is cut short");
    const uint8_t opcode = r.U8();
    const uint64_t len = r.U64();
    if (len > r.left())
      throw std::runtime_error("chunk " + At(path_, chunk_offset_) +
                               ": a record runs past its end");
    const uint8_t* content = r.Take(len);
    chunk_at_ += kPrefix + len;
    if (opcode == op::kMessage) {
      *out = ParseMessage(content, len);
      return true;
    }
    Record(opcode, content, len);
  }
  return false;
}

std::optional<McapMessage> McapReader::Next() {
  McapMessage m;
  for (;;) {
    if (NextInChunk(&m)) return m;
    if (done_) return std::nullopt;
    uint8_t opcode = 0;
    const uint64_t at = offset_;
    if (!NextRecord(&opcode, &record_)) {
      done_ = true;
      return std::nullopt;
    }
    good_ = offset_;
    switch (opcode) {
      case op::kMessage:
        return ParseMessage(record_.data(), record_.size());
      case op::kChunk: {
        ByteReader r(record_.data(), record_.size(), "chunk");
        r.U64();  // message_start_time
        r.U64();  // message_end_time
        const uint64_t uncompressed_size = r.U64();
        const uint32_t crc = r.U32();
        const std::string compression = r.String();
        const uint64_t n = r.U64();
        const uint8_t* records = r.Take(n);
        chunk_ = Decompress(compression, records, n, uncompressed_size);
        if (crc != 0 && Crc32(0, chunk_.data(), chunk_.size()) != crc)
          throw std::runtime_error("chunk " + At(path_, at) +
                                   ": CRC mismatch (the file is corrupt)");
        chunk_at_ = 0;
        chunk_offset_ = at;
        break;
      }
      case op::kDataEnd:
        complete_ = true;
        done_ = true;
        return std::nullopt;
      case op::kFooter:  // a file without a DataEnd (allowed before the summary existed)
        complete_ = done_ = true;
        return std::nullopt;
      default:
        Record(opcode, record_.data(), record_.size());  // schemas, channels; the rest is skipped
    }
  }
}

std::optional<McapSummary> ReadSummary(const std::string& path) {
  uint64_t size = 0;
  std::FILE* f = Open(path, &size);
  struct Closer {
    std::FILE* f;
    ~Closer() { std::fclose(f); }
  } closer{f};
  constexpr size_t kFooter = kPrefix + 8 + 8 + 4;
  if (size < 2 * sizeof kMagic + kFooter) return std::nullopt;
  uint8_t tail[kFooter + sizeof kMagic];
  ReadAt(f, path, size - sizeof tail, tail, sizeof tail);
  if (std::memcmp(tail + kFooter, kMagic, sizeof kMagic) != 0 || tail[0] != op::kFooter)
    return std::nullopt;
  ByteReader footer(tail + 1, kFooter - 1, "footer");
  if (footer.U64() != 20) return std::nullopt;
  const uint64_t summary_start = footer.U64();
  footer.U64();  // summary_offset_start
  const uint32_t crc = footer.U32();
  const uint64_t footer_at = size - sizeof tail;
  if (summary_start == 0) return std::nullopt;
  if (summary_start >= footer_at)
    throw std::runtime_error("footer of '" + path + "' points past itself");

  std::vector<uint8_t> s(footer_at + kPrefix + 16 - summary_start);  // through summary_offset_start
  ReadAt(f, path, summary_start, s.data(), s.size());
  McapSummary out;
  out.crc_ok = crc == 0 || Crc32(0, s.data(), s.size()) == crc;
  ByteReader r(s.data(), footer_at - summary_start, "summary");
  while (r.left() > 0) {
    const uint8_t opcode = r.U8();
    const uint64_t len = r.U64();
    const uint8_t* content = r.Take(len);
    ByteReader c(content, len, "summary record");
    if (opcode == op::kChannel) {
      out.channels.push_back(ParseChannel(content, len));
    } else if (opcode == op::kStatistics) {
      out.message_count = c.U64();
      c.U16();  // schemas
      c.U32();  // channels
      c.U32();  // attachments
      c.U32();  // metadata
      out.chunk_count = c.U32();
      out.start_time = c.U64();
      out.end_time = c.U64();
      const uint32_t n = c.U32();
      ByteReader m(c.Take(n), n, "statistics");
      while (m.left() > 0) {
        const uint16_t ch = m.U16();
        out.per_channel[ch] = m.U64();
      }
    } else if (opcode == op::kChunkIndex) {
      McapChunkInfo ci;
      ci.start_time = c.U64();
      ci.end_time = c.U64();
      ci.offset = c.U64();
      ci.length = c.U64();
      const uint32_t n = c.U32();
      ByteReader m(c.Take(n), n, "chunk index");
      while (m.left() > 0) {
        const uint16_t ch = m.U16();
        ci.message_index_offsets[ch] = m.U64();
      }
      c.U64();  // message_index_length
      ci.compression = c.String();
      ci.compressed_size = c.U64();
      ci.uncompressed_size = c.U64();
      out.chunks.push_back(std::move(ci));
    }
  }
  return out;
}

}  // namespace sleigh::record
