// Fuzz target: raw CDR bytes of every topic a sleigh program reads -> Cyclone's deserializer ->
// the translation to owned types (sleighd: server/dds translate.h into core commands; the client
// library: sleigh/wire/translate.h). Input: one byte that picks the topic (wire_topics.h), then
// the serialized sample with its 4-byte encapsulation header.
// Findings: a sanitizer report, or a translation breaking its contract:
//   sleighd's FromWire never throws (a malformed request becomes an InvalidCommand);
//   sleigh::wire's FromWire throws nothing but std::invalid_argument;
//   a request or goal sleighd accepts can be sent again by the client library (ToWire, the
//   deserializer and FromWire accept what ToWire writes).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <variant>

#include "cdr_sample.h"
#include "sleigh/server/dds/translate.h"
#include "sleigh/wire/translate.h"
#include "wire_topics.h"

namespace {

using sleigh::fuzz::CdrType;
using sleigh::fuzz::WithSample;
namespace wire = sleigh::wire;
namespace server = sleigh::server;

[[noreturn]] void Finding(const char* what) {
  std::fprintf(stderr, "finding: %s\n", what);
  std::abort();
}

const CdrType& TypeOf(int topic) {
  static std::unique_ptr<CdrType> types[sleigh::fuzz::kTopicCount];
  if (!types[topic])
    types[topic] = std::make_unique<CdrType>(sleigh::fuzz::kWireTopics[topic].desc);
  return *types[topic];
}

// The client's FromWire: a typed refusal is fine, anything else escapes (and is a finding).
template <class Sample>
void ClientReads(const Sample& s) {
  try {
    (void)wire::FromWire(s);
  } catch (const std::invalid_argument&) {
  }
}

bool Refused(const server::Envelope& e) {
  const auto* notice = std::get_if<server::Notice>(&e.command);
  return notice != nullptr && std::holds_alternative<server::InvalidCommand>(*notice);
}

// What sleighd accepted goes back on the wire and must be accepted again.
void Resend(const sleigh_Request& in) {
  wire::RequestBuffer buffer;
  wire::ToWire(wire::FromWire(in.body), &buffer);
  sleigh_Request again = in;
  again.body = buffer.body;
  const CdrType& type = TypeOf(0);
  const std::vector<uint8_t> bytes = type.Write(&again, 2);
  if (!WithSample<sleigh_Request>(type, bytes.data(), bytes.size(), [](const sleigh_Request& r) {
        if (Refused(server::dds::FromWire(r))) Finding("a resent request is refused");
      }))
    Finding("the deserializer drops a request ToWire wrote");
}

void Resend(const sleigh_Goal& in) {
  wire::GoalBuffer buffer;
  wire::ToWire(wire::FromWire(in), &buffer);
  const CdrType& type = TypeOf(2);
  const std::vector<uint8_t> bytes = type.Write(&buffer.sample, 2);
  if (!WithSample<sleigh_Goal>(type, bytes.data(), bytes.size(), [](const sleigh_Goal& g) {
        if (Refused(server::dds::FromWire(g))) Finding("a resent goal is refused");
      }))
    Finding("the deserializer drops a goal ToWire wrote");
}

// sleighd's FromWire, with the documented no-throw contract checked.
template <class Sample>
void ServerReads(const Sample& s) {
  server::Envelope e;
  try {
    e = server::dds::FromWire(s);
  } catch (...) {
    Finding("sleighd's FromWire threw");
  }
  if constexpr (std::is_same_v<Sample, sleigh_Request> || std::is_same_v<Sample, sleigh_Goal>)
    if (!Refused(e)) Resend(s);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int topic = data[0] % sleigh::fuzz::kTopicCount;
  const CdrType& type = TypeOf(topic);
  const uint8_t* cdr = data + 1;
  const size_t n = size - 1;
  switch (topic) {
    case 0:
      WithSample<sleigh_Request>(type, cdr, n, [](const auto& s) { ServerReads(s); });
      break;
    case 1:
      WithSample<sleigh_TorqueCommand>(type, cdr, n, [](const auto& s) {
        ServerReads(s);
        ClientReads(s);
      });
      break;
    case 2:
      WithSample<sleigh_Goal>(type, cdr, n, [](const auto& s) {
        ServerReads(s);
        ClientReads(s);
      });
      break;
    case 3:
      WithSample<sleigh_InstanceInfo>(type, cdr, n, [](const auto& s) { ClientReads(s); });
      break;
    case 4:
      WithSample<sleigh_Reply>(type, cdr, n, [](const auto& s) { ClientReads(s); });
      break;
    case 5:
      WithSample<sleigh_State>(type, cdr, n, [](const auto& s) { ClientReads(s); });
      break;
    case 6:
      WithSample<sleigh_Event>(type, cdr, n, [](const auto& s) { ClientReads(s); });
      break;
    case 7:
      WithSample<sleigh_Clock>(type, cdr, n, [](const auto& s) { ClientReads(s); });
      break;
    case 8:
      WithSample<sleigh_ControllerStatus>(type, cdr, n, [](const auto& s) { ClientReads(s); });
      break;
    case 9:
      WithSample<sleigh_ServerInfo>(type, cdr, n, [](const auto& s) { ClientReads(s); });
      break;
    default:
      break;
  }
  return 0;
}
