// Text that crosses the wire: bounded strings are cut on a UTF-8 character boundary, so a cut
// never leaves half a multi-byte character behind (a JSON printer refuses such a string).
#pragma once

#include <cstddef>
#include <string>

namespace sleigh::protocol {

// The length of the longest prefix of `text` of at most `max_bytes` bytes that does not end
// inside a UTF-8 sequence. Backs off at most 3 bytes (the longest sequence is 4), so invalid
// input is still cut near max_bytes.
inline size_t Utf8PrefixLength(const char* text, size_t size, size_t max_bytes) {
  if (size <= max_bytes) return size;
  size_t n = max_bytes;
  // text[n] is the first byte left out: a continuation byte (10xxxxxx) means the cut is inside
  // a character that began before it.
  for (int back = 0; back < 3 && n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80;
       ++back)
    --n;
  if ((static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) return max_bytes;  // not UTF-8 there
  return n;
}
inline size_t Utf8PrefixLength(const std::string& text, size_t max_bytes) {
  return Utf8PrefixLength(text.data(), text.size(), max_bytes);
}

}  // namespace sleigh::protocol
