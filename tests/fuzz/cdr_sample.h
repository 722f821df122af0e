// Raw CDR bytes -> a sample of an idlc-generated type, through Cyclone's own deserializer, as a
// reader does with a sample that arrives from the network (no domain, no network):
//   bytes = 4-byte encapsulation header (identifier BE16, options BE16) + payload;
//   the identifier picks the byte order and XCDR version (XCDR1: CDR_BE/CDR_LE; XCDR2: CDR2_*,
//   D_CDR2_* for @appendable types); the format must match the type's, as Cyclone checks;
//   dds_stream_normalize validates (and byte-swaps) the payload, drops it when malformed
//   (over-bound strings, unknown union cases, out-of-range enums, truncation);
//   the key is extracted as the reader's serdata does; dds_stream_read_sample fills the sample.
// This is serdata_default_from_ser + to_sample of Cyclone 0.10 with the sertype built by hand
// (ddsi_sertype_default_init is not exported).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata_default.h>

namespace sleigh::fuzz {

class CdrType {
 public:
  explicit CdrType(const dds_topic_descriptor_t* desc);
  CdrType(const CdrType&) = delete;
  CdrType& operator=(const CdrType&) = delete;

  // Deserializes `data` into `sample` (zeroed, desc->m_size bytes). false: Cyclone would drop it.
  // On true the caller frees the sample's contents with Free().
  bool Read(const uint8_t* data, size_t size, void* sample) const;
  void Free(void* sample) const;
  // The bytes a writer would send for `sample` (header + payload), in XCDR `version` (1 or 2).
  std::vector<uint8_t> Write(const void* sample, uint32_t xcdr_version) const;

 private:
  const dds_topic_descriptor_t* desc_;
  std::vector<ddsi_sertype_default_desc_key_t> keys_;
  ddsi_sertype_default type_{};
};

// Reads a T from `data` with `type` and hands it to f; the sample is freed afterwards. false: the
// bytes were dropped by the deserializer and f was not called.
template <class T, class F>
bool WithSample(const CdrType& type, const uint8_t* data, size_t size, F f) {
  T sample{};
  if (!type.Read(data, size, &sample)) return false;
  struct Freer {
    const CdrType& type;
    T* sample;
    ~Freer() { type.Free(sample); }
  } freer{type, &sample};
  f(static_cast<const T&>(sample));
  return true;
}

}  // namespace sleigh::fuzz
