#include "cdr.h"

#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "sleigh/record/recording.h"

namespace sleigh::record {
namespace {

// RTPS encapsulation identifiers (DDSI-RTPS 2.5 §10.5, DDS-XTypes 1.3 §7.6.3.1.2), big-endian
// on the wire: plain, delimited (DHEADER) and parameter-list XCDR2; plain XCDR1.
struct Encapsulation {
  uint32_t xcdr_version;
  bool big_endian;
};

Encapsulation EncapsulationOf(uint16_t id, const char* type) {
  switch (id) {
    case 0x0000:
      return {CDR_ENC_VERSION_1, true};
    case 0x0001:
      return {CDR_ENC_VERSION_1, false};
    case 0x0006:
    case 0x0008:
    case 0x000a:
      return {CDR_ENC_VERSION_2, true};
    case 0x0007:
    case 0x0009:
    case 0x000b:
      return {CDR_ENC_VERSION_2, false};
    default:
      throw CdrError(std::string(type) + ": unsupported CDR encapsulation 0x" + [&] {
        char hex[8];
        std::snprintf(hex, sizeof hex, "%04x", id);
        return std::string(hex);
      }());
  }
}

}  // namespace

void ReadCdr(const uint8_t* data, size_t size, const dds_topic_descriptor_t& desc, void* sample) {
  const char* type = desc.m_typename;
  if (size < 4)
    throw CdrError(std::string(type) + ": " + std::to_string(size) +
                   " bytes, no encapsulation header");
  const Encapsulation e = EncapsulationOf(static_cast<uint16_t>(data[0] << 8 | data[1]), type);
  // The two low bits of the (big-endian) options: padding bytes at the end, not part of the data.
  const uint32_t padding = data[3] & 3u;
  if (size - 4 < padding) throw CdrError(std::string(type) + ": padding longer than the payload");
  const auto payload = static_cast<uint32_t>(size - 4 - padding);
  // Normalizing works in place and reads 8-byte fields at 8-byte aligned offsets: an aligned copy.
  std::vector<uint64_t> buffer((payload + 7) / 8);
  std::memcpy(buffer.data(), data + 4, payload);
  char* bytes = reinterpret_cast<char*>(buffer.data());
  uint32_t offset = 0;
  const bool swap = e.big_endian != (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__);
  if (dds_stream_normalize_data(bytes, &offset, payload, swap, e.xcdr_version, desc.m_ops) ==
      nullptr)
    throw CdrError(std::string(type) + ": " + std::to_string(size) +
                   " bytes that are not a valid sample");
  dds_istream_t in;
  dds_istream_init(&in, payload, bytes, e.xcdr_version);
  dds_stream_read(&in, static_cast<char*>(sample), desc.m_ops);
  dds_istream_fini(&in);
}

void FreeCdrSample(void* sample, const dds_topic_descriptor_t& desc) {
  dds_stream_free_sample(sample, desc.m_ops);
}

}  // namespace sleigh::record
