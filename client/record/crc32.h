// CRC-32 (ISO-HDLC: reflected polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF), the CRC
// the MCAP specification uses for chunks, the data section and the summary. "123456789" ->
// 0xCBF43926.
#pragma once

#include <cstddef>
#include <cstdint>

namespace sleigh::record {

// The CRC of `crc`'s bytes followed by these: Crc32(Crc32(0, a), b) == Crc32 of a then b.
uint32_t Crc32(uint32_t crc, const uint8_t* data, size_t size);

}  // namespace sleigh::record
