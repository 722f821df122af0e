#include "cdr_sample.h"

#include <cstdio>
#include <cstring>

#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/q_protocol.h>

namespace sleigh::fuzz {
namespace {

// The encapsulation identifiers a reader's serdata accepts (is_valid_xcdr_id of later Cyclone
// releases). Not CDR_ENC_IS_VALID of q_protocol.h: on a little-endian host it passes identifiers
// whose first wire byte is not 0 (e.g. fe 00), and libddsc 0.10.2 then aborts in the
// deserializer (the first finding of this target; README.md says what is known about it).
bool ValidIdentifier(uint16_t id) {
  switch (id) {
    case CDR_LE:
    case CDR_BE:
    case CDR2_LE:
    case CDR2_BE:
    case D_CDR2_LE:
    case D_CDR2_BE:
    case PL_CDR2_LE:
    case PL_CDR2_BE:
      return true;
    // PL_CDR_LE/BE: ddsi_sertype_enc_id_enc_format of 0.10.2 aborts on them (found by this target,
    // corpus/wire/crash-pl-cdr-id); whether a real reader checks them before is not verified.
    default:
      return false;
  }
}

}  // namespace

CdrType::CdrType(const dds_topic_descriptor_t* desc) : desc_(desc) {
  // As ddsi_sertype_default_init fills it from the descriptor.
  for (uint32_t i = 0; i < desc->m_nkeys; ++i)
    keys_.push_back({desc->m_keys[i].m_offset, desc->m_keys[i].m_idx});
  type_.type.size = desc->m_size;
  type_.type.align = desc->m_align;
  type_.type.flagset = desc->m_flagset;
  type_.type.keys = {static_cast<uint32_t>(keys_.size()), keys_.data()};
  type_.type.ops = {desc->m_nops, const_cast<uint32_t*>(desc->m_ops)};
  enum ddsi_sertype_extensibility ext = DDSI_SERTYPE_EXT_FINAL;
  (void)dds_stream_extensibility(desc->m_ops, &ext);
  type_.encoding_format = ddsi_sertype_extensibility_enc_format(ext);
  type_.write_encoding_version = dds_stream_minimum_xcdr_version(desc->m_ops);
  type_.opt_size_xcdr1 = dds_stream_check_optimize(&type_.type, CDR_ENC_VERSION_1);
  type_.opt_size_xcdr2 = dds_stream_check_optimize(&type_.type, CDR_ENC_VERSION_2);
}

bool CdrType::Read(const uint8_t* data, size_t size, void* sample) const {
  if (size < 4 || size > UINT32_MAX / 2) return false;
  uint16_t identifier = 0;  // in the byte order of the wire, as the CDR_* constants are
  std::memcpy(&identifier, data, 2);
  const uint32_t pad = data[3] & 3u;  // options (big-endian): the payload's padding bytes
  if (!ValidIdentifier(identifier)) return false;
  // normalize works in place (it byte-swaps): a private, aligned copy of the payload.
  std::vector<uint64_t> storage((size - 4 + 7) / 8 + 1);
  char* payload = reinterpret_cast<char*>(storage.data());
  std::memcpy(payload, data + 4, size - 4);
  auto payload_size = static_cast<uint32_t>(size - 4);

  const bool needs_bswap = !CDR_ENC_IS_NATIVE(identifier);
  identifier = CDR_ENC_TO_NATIVE(identifier);
  const uint32_t xcdr_version = ddsi_sertype_enc_id_xcdr_version(identifier);
  if (ddsi_sertype_enc_id_enc_format(identifier) != type_.encoding_format) return false;
  if (payload_size < pad) return false;
  uint32_t actual_size = 0;
  if (!dds_stream_normalize(payload, payload_size - pad, needs_bswap, xcdr_version, &type_, false,
                            &actual_size))
    return false;

  // The key, as the reader's serdata extracts it (an instance handle is looked up from it).
  {
    dds_istream_t is;
    dds_istream_init(&is, actual_size, payload, xcdr_version);
    dds_ostream_t os;
    dds_ostream_init(&os, 0, CDR_ENC_VERSION_2);
    const bool key_ok = dds_stream_extract_key_from_data(&is, &os, &type_);
    dds_ostream_fini(&os);
    if (!key_ok) return false;
  }

  dds_istream_t is;
  dds_istream_init(&is, actual_size, payload, xcdr_version);
  std::memset(sample, 0, desc_->m_size);
  // An abort in here is a finding (finding 2 was one: README.md).
  dds_stream_read_sample(&is, sample, &type_);
  return true;
}

void CdrType::Free(void* sample) const { dds_stream_free_sample(sample, desc_->m_ops); }

std::vector<uint8_t> CdrType::Write(const void* sample, uint32_t xcdr_version) const {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, xcdr_version);
  const bool ok = dds_stream_write_sample(&os, sample, &type_);
  const uint16_t identifier =
      ddsi_sertype_get_native_enc_identifier(xcdr_version, type_.encoding_format);
  std::vector<uint8_t> out(4);
  std::memcpy(out.data(), &identifier, 2);
  if (ok) out.insert(out.end(), os.m_buffer, os.m_buffer + os.m_index);
  dds_ostream_fini(&os);
  return out;
}

}  // namespace sleigh::fuzz
