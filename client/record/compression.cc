#include "compression.h"

#include <lz4frame.h>
#include <zstd.h>

#include <memory>
#include <stdexcept>

namespace sleigh::record {
namespace {

// Level 1: the recorder compresses on its one thread while it takes samples, so speed first
// (about 3x smaller for sleigh states; higher levels gain little on them).
constexpr int kZstdLevel = 1;

std::vector<uint8_t> Zstd(const uint8_t* in, size_t size) {
  std::vector<uint8_t> out(ZSTD_compressBound(size));
  const size_t n = ZSTD_compress(out.data(), out.size(), in, size, kZstdLevel);
  if (ZSTD_isError(n))
    throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

std::vector<uint8_t> Lz4(const uint8_t* in, size_t size) {
  LZ4F_preferences_t prefs{};
  prefs.frameInfo.contentSize = size;  // lets a reader size its buffer from the frame alone
  std::vector<uint8_t> out(LZ4F_compressFrameBound(size, &prefs));
  const size_t n = LZ4F_compressFrame(out.data(), out.size(), in, size, &prefs);
  if (LZ4F_isError(n))
    throw std::runtime_error(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
  out.resize(n);
  return out;
}

struct Lz4Context {
  LZ4F_dctx* ctx = nullptr;
  Lz4Context() {
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)))
      throw std::runtime_error("lz4: cannot create a decompression context");
  }
  ~Lz4Context() { LZ4F_freeDecompressionContext(ctx); }
};

std::vector<uint8_t> Unlz4(const uint8_t* in, size_t size, uint64_t uncompressed_size) {
  Lz4Context d;
  std::vector<uint8_t> out(uncompressed_size);
  size_t in_at = 0, out_at = 0;
  for (;;) {
    size_t in_n = size - in_at, out_n = out.size() - out_at;
    const size_t hint =
        LZ4F_decompress(d.ctx, out.data() + out_at, &out_n, in + in_at, &in_n, nullptr);
    if (LZ4F_isError(hint))
      throw std::runtime_error(std::string("lz4 chunk is corrupt: ") + LZ4F_getErrorName(hint));
    in_at += in_n;
    out_at += out_n;
    if (hint == 0) break;  // the frame is complete
    if (in_n == 0 && out_n == 0)
      throw std::runtime_error("lz4 chunk is cut short or larger than its stated size");
  }
  if (out_at != out.size())
    throw std::runtime_error("lz4 chunk decompressed to a size other than stated");
  return out;
}

std::vector<uint8_t> Unzstd(const uint8_t* in, size_t size, uint64_t uncompressed_size) {
  std::vector<uint8_t> out(uncompressed_size);
  const size_t n = ZSTD_decompress(out.data(), out.size(), in, size);
  if (ZSTD_isError(n))
    throw std::runtime_error(std::string("zstd chunk is corrupt: ") + ZSTD_getErrorName(n));
  if (n != out.size())
    throw std::runtime_error("zstd chunk decompressed to a size other than stated");
  return out;
}

}  // namespace

std::vector<uint8_t> Compress(Compression c, const uint8_t* in, size_t size) {
  switch (c) {
    case Compression::kNone:
      return std::vector<uint8_t>(in, in + size);
    case Compression::kZstd:
      return Zstd(in, size);
    case Compression::kLz4:
      return Lz4(in, size);
  }
  throw std::logic_error("unknown compression");
}

std::vector<uint8_t> Decompress(const std::string& name, const uint8_t* in, size_t size,
                                uint64_t uncompressed_size) {
  if (name.empty()) {
    if (size != uncompressed_size)
      throw std::runtime_error("uncompressed chunk with two different sizes");
    return std::vector<uint8_t>(in, in + size);
  }
  if (name == "zstd") return Unzstd(in, size, uncompressed_size);
  if (name == "lz4") return Unlz4(in, size, uncompressed_size);
  throw std::runtime_error("chunk compression '" + name + "' is not supported (only zstd and lz4)");
}

}  // namespace sleigh::record
