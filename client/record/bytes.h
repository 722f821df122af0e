// Little-endian fields of MCAP records (the specification's "Serialization" section): fixed-width
// integers, String = uint32 length + UTF-8, Bytes, Map and Array = uint32 byte length + entries.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace sleigh::record {

// Appends fields to a byte vector.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<uint8_t>* out) : out_(out) {}
  void U8(uint8_t v) { out_->push_back(v); }
  void U16(uint16_t v) { Le(v, 2); }
  void U32(uint32_t v) { Le(v, 4); }
  void U64(uint64_t v) { Le(v, 8); }
  void Raw(const void* data, size_t size) {
    const auto* p = static_cast<const uint8_t*>(data);
    out_->insert(out_->end(), p, p + size);
  }
  void String(const std::string& s) {
    U32(static_cast<uint32_t>(s.size()));
    Raw(s.data(), s.size());
  }
  // Reserves a uint32 or uint64 length at the current end; Patch* writes it later.
  size_t Mark32() { return Reserve(4); }
  size_t Mark64() { return Reserve(8); }
  // The bytes written since the mark (after the length field itself).
  void Patch32(size_t mark) { Put(mark, out_->size() - mark - 4, 4); }
  void Patch64(size_t mark) { Put(mark, out_->size() - mark - 8, 8); }
  size_t size() const { return out_->size(); }

 private:
  void Le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_->push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  size_t Reserve(int n) {
    const size_t at = out_->size();
    out_->resize(at + n);
    return at;
  }
  void Put(size_t at, uint64_t v, int n) {
    for (int i = 0; i < n; ++i) (*out_)[at + i] = static_cast<uint8_t>(v >> (8 * i));
  }
  std::vector<uint8_t>* out_;
};

// Reads fields from a byte range; every read past the end throws std::runtime_error naming
// `what` (the record being parsed).
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size, const char* what)
      : p_(data), end_(data + size), what_(what) {}
  uint8_t U8() { return static_cast<uint8_t>(Le(1)); }
  uint16_t U16() { return static_cast<uint16_t>(Le(2)); }
  uint32_t U32() { return static_cast<uint32_t>(Le(4)); }
  uint64_t U64() { return Le(8); }
  std::string String() {
    const uint32_t n = U32();
    const uint8_t* s = Take(n);
    return std::string(reinterpret_cast<const char*>(s), n);
  }
  // `n` bytes, pointing into the range.
  const uint8_t* Take(uint64_t n) {
    if (n > static_cast<uint64_t>(end_ - p_))
      throw std::runtime_error(std::string(what_) + " record is cut short");
    const uint8_t* at = p_;
    p_ += n;
    return at;
  }
  size_t left() const { return static_cast<size_t>(end_ - p_); }
  const uint8_t* here() const { return p_; }

 private:
  uint64_t Le(int n) {
    const uint8_t* b = Take(n);
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(b[i]) << (8 * i);
    return v;
  }
  const uint8_t* p_;
  const uint8_t* end_;
  const char* what_;
};

// MCAP opcodes (specification, "Records").
namespace op {
inline constexpr uint8_t kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04,
                         kMessage = 0x05, kChunk = 0x06, kMessageIndex = 0x07, kChunkIndex = 0x08,
                         kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F;
}  // namespace op

// 0x89 "MCAP" '0' "\r\n": the first and last 8 bytes of a file; '0' is the major version.
inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

}  // namespace sleigh::record
