// What sleigh-record writes, for the programs that read it back (sleigh-replay, sleigh-analyze
// export) without DDS entities.
//
// A recording is an MCAP file (mcap_writer.h) with one channel per recorded DDS topic, named as
// the topic ("sleigh/state", ...), message encoding "cdr": each message is the sample's CDR bytes
// exactly as they came off the wire (the 4-byte RTPS encapsulation header, XCDR1 for the @final
// types, XCDR2 for the @appendable ones, then the payload). Every channel's schema is the whole of
// idl/sleigh.idl (encoding "omgidl"), named by the IDL type ("sleigh::State"). Log time: when the
// recorder took the sample [ns since the Unix epoch]; publish time: the writer's source timestamp.
//
// A catalogue entry that leaves (kill: disposed; its server gone: no writers) has no sample of
// its own on DDS; it is recorded as the entry's last sample again, on the channel
// "sleigh/instances/disposed" or "sleigh/instances/no_writers" (schema sleigh::InstanceInfo).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "sleigh/protocol/types.h"

namespace sleigh::record {

inline constexpr const char* kInstancesDisposed = "sleigh/instances/disposed";
inline constexpr const char* kInstancesNoWriters = "sleigh/instances/no_writers";

// Short topic names ("state", ... as `sleighctl topic` names them), every recordable one and the
// default set (everything needed to know what happened and why: all but controller, servers).
std::vector<std::string> RecordableTopics();
std::vector<std::string> DefaultTopics();

// The text of idl/sleigh.idl, compiled in.
const std::string& SleighIdl();

// Bytes that are not a sample of the type (wrong encapsulation, cut short, out of bounds).
class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A recorded message (encapsulation header + payload) as its protocol type, decoded by Cyclone's
// own deserializer from the generated type's ops (no DDS entity, no domain). For T in State,
// InstanceInfo, Event, Clock, ControllerReport, ServerInfo. Throws CdrError.
template <class T>
T Decode(const uint8_t* data, size_t size);

}  // namespace sleigh::record
