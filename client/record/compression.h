// Chunk compression: zstd (one frame per chunk) and lz4 (the LZ4 frame format), as the MCAP
// registry names them, through Debian's libzstd and liblz4.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sleigh/record/mcap_writer.h"

namespace sleigh::record {

// `in` compressed with `c` (kNone: a copy). Throws std::runtime_error when the library fails.
std::vector<uint8_t> Compress(Compression c, const uint8_t* in, size_t size);
// `in` decompressed by the chunk's compression name ("", "zstd", "lz4") to exactly
// `uncompressed_size` bytes; throws std::runtime_error for an unknown name or corrupt data.
std::vector<uint8_t> Decompress(const std::string& name, const uint8_t* in, size_t size,
                                uint64_t uncompressed_size);

}  // namespace sleigh::record
