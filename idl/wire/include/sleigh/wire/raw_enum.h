// An IDL enum member (or union discriminator) of a received sample, as the wire delivered it.
// libddsc 0.10.2 does not always reject an out-of-range enumerator (a forged sample whose nested
// DHEADER is shorter than its members: tests/fuzz/README.md, finding 4), and loading such a
// value through the C enum type is undefined behaviour: read its bytes, compare the integer.
#pragma once

#include <cstdint>
#include <cstring>

namespace sleigh::wire {

template <class E>
int32_t RawEnum(const E& value) {
  static_assert(sizeof(E) == sizeof(int32_t), "an IDL enum is 32 bits");
  int32_t v;
  std::memcpy(&v, &value, sizeof v);
  return v;
}

}  // namespace sleigh::wire
