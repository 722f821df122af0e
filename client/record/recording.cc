#include "sleigh/record/recording.h"

#include <type_traits>
#include <utility>

#include "cdr.h"
#include "recorded_topics.h"
#include "sleigh/wire/translate.h"

namespace sleigh::record {

std::vector<std::string> RecordableTopics() {
  std::vector<std::string> out;
  for (const RecordedTopic& t : RecordedTopics()) out.push_back(t.short_name);
  return out;
}

std::vector<std::string> DefaultTopics() {
  std::vector<std::string> out;
  for (const RecordedTopic& t : RecordedTopics())
    if (t.topic != wire::Topic::kController && t.topic != wire::Topic::kServers)
      out.push_back(t.short_name);
  return out;
}

template <class T>
T Decode(const uint8_t* data, size_t size) {
  using Sample = decltype(std::declval<wire::WireBuffer<T>>().sample);
  CdrSample<Sample> s(*wire::TopicOf<T>::Descriptor(), data, size);
  try {
    return wire::FromWire(s.get());
  } catch (const std::invalid_argument& e) {  // valid CDR that this version cannot represent
    throw CdrError(std::string(wire::TopicOf<T>::Descriptor()->m_typename) + ": " + e.what());
  }
}

template protocol::State Decode<protocol::State>(const uint8_t*, size_t);
template protocol::InstanceInfo Decode<protocol::InstanceInfo>(const uint8_t*, size_t);
template protocol::Event Decode<protocol::Event>(const uint8_t*, size_t);
template protocol::Clock Decode<protocol::Clock>(const uint8_t*, size_t);
template protocol::ControllerReport Decode<protocol::ControllerReport>(const uint8_t*, size_t);
template protocol::ServerInfo Decode<protocol::ServerInfo>(const uint8_t*, size_t);

}  // namespace sleigh::record
