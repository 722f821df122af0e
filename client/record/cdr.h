// Recorded CDR bytes -> idlc-generated C samples, with Cyclone DDS 0.10.2's own stream functions
// (dds/ddsi/ddsi_cdrstream.h: dds_stream_normalize_data checks the bytes against the type's ops
// and swaps a big-endian payload, dds_stream_read fills the sample), from the generated
// descriptor's ops alone: no sertype, no DDS entity, no domain. DDS adapter code of
// client/record only (it includes the generated types).
#pragma once

#include <dds/dds.h>

#include <cstddef>
#include <cstdint>

namespace sleigh::record {

// Decodes `data` (the 4-byte encapsulation header, then the payload) into `*sample`, which must
// be a zeroed sample of `desc`'s type. Throws CdrError (recording.h). On success the sample owns
// what it points to: free it with dds_stream_free_sample(sample, desc.m_ops) (CdrSample does).
void ReadCdr(const uint8_t* data, size_t size, const dds_topic_descriptor_t& desc, void* sample);

// A decoded C sample that frees its strings and sequences when it goes.
template <class C>
class CdrSample {
 public:
  CdrSample(const dds_topic_descriptor_t& desc, const uint8_t* data, size_t size) : desc_(desc) {
    ReadCdr(data, size, desc, &value_);
  }
  ~CdrSample();
  CdrSample(const CdrSample&) = delete;
  CdrSample& operator=(const CdrSample&) = delete;
  const C& get() const { return value_; }
  C& get() { return value_; }

 private:
  const dds_topic_descriptor_t& desc_;
  C value_{};
};

void FreeCdrSample(void* sample, const dds_topic_descriptor_t& desc);
template <class C>
CdrSample<C>::~CdrSample() {
  FreeCdrSample(&value_, desc_);
}

}  // namespace sleigh::record
