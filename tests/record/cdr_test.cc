// Decoding recorded CDR bytes into protocol types (sleigh/record/recording.h) with Cyclone's own
// deserializer. The bytes here are made by Cyclone's serializer (dds_stream_write, the function
// behind every dds_write) in both encodings our types use on the wire: XCDR1 for the @final
// State, XCDR2 with a DHEADER for the @appendable InstanceInfo. Bytes from a real server are
// decoded in record_e2e_test.cc, and by the official TypeScript decoder too.
#include <gtest/gtest.h>

#include <dds/ddsi/ddsi_cdrstream.h>

#include <algorithm>
#include <vector>

#include "sleigh/record/recording.h"
#include "sleigh/wire/translate.h"

namespace sleigh::record {
namespace {

// The encapsulation header (identifier big-endian, options 0), then the payload.
std::vector<uint8_t> Serialize(const void* sample, const dds_topic_descriptor_t& desc,
                               uint32_t xcdr, uint16_t id) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, xcdr);
  dds_stream_write(&os, static_cast<const char*>(sample), desc.m_ops);
  std::vector<uint8_t> out(4 + os.m_index, 0);
  out[0] = static_cast<uint8_t>(id >> 8);
  out[1] = static_cast<uint8_t>(id & 0xFF);
  std::copy(os.m_buffer, os.m_buffer + os.m_index, out.begin() + 4);
  dds_ostream_fini(&os);
  return out;
}

protocol::State AState() {
  protocol::State s;
  s.id = "viscous-1";
  s.seq = 4242;
  s.t = 42.42;
  s.x = {1.5, -2.25, 7.0, 0.125, 0.3, -0.01};
  s.nq = 4;
  s.tau = 0.75;
  s.lambda = -0.5;
  s.energy = 0.0625;
  s.mode = protocol::ControlMode::kSpeedHeading;
  return s;
}

TEST(Decode, StateFromXcdr1) {
  const protocol::State s = AState();
  wire::WireBuffer<protocol::State> b;
  wire::ToWire(s, &b);
  const auto bytes = Serialize(&b.sample, sleigh_State_desc, CDR_ENC_VERSION_1, 0x0001);
  const protocol::State d = Decode<protocol::State>(bytes.data(), bytes.size());
  EXPECT_EQ(d.id, s.id);
  EXPECT_EQ(d.seq, s.seq);
  EXPECT_EQ(d.t, s.t);
  EXPECT_EQ(d.x, s.x);
  EXPECT_EQ(d.nq, s.nq);
  EXPECT_EQ(d.tau, s.tau);
  EXPECT_EQ(d.lambda, s.lambda);
  EXPECT_EQ(d.energy, s.energy);
  EXPECT_EQ(d.mode, s.mode);
  EXPECT_EQ(d.status, s.status);
}

TEST(Decode, InstanceInfoFromDelimitedXcdr2) {
  protocol::InstanceInfo i;
  i.id = "rotor";
  i.model = "passive_rotor";
  i.server = "sleighd-1";
  i.params = {{"eps", 0.2}, {"K", 1.1}};
  i.shape_names = {"delta"};
  i.velocity_names = {"u", "Omega", "omega"};
  i.torque_limit = 5.0;
  i.spawned_at = 1.25;
  wire::WireBuffer<protocol::InstanceInfo> b;
  wire::ToWire(i, &b);
  const auto bytes = Serialize(&b.sample, sleigh_InstanceInfo_desc, CDR_ENC_VERSION_2, 0x0009);
  const protocol::InstanceInfo d = Decode<protocol::InstanceInfo>(bytes.data(), bytes.size());
  EXPECT_EQ(d.id, i.id);
  EXPECT_EQ(d.model, i.model);
  EXPECT_EQ(d.server, i.server);
  EXPECT_EQ(d.params, i.params);
  EXPECT_EQ(d.StateNames(), i.StateNames());
  EXPECT_EQ(d.torque_limit, i.torque_limit);
  EXPECT_EQ(d.spawned_at, i.spawned_at);
}

TEST(Decode, BytesThatAreNotASampleAreACdrError) {
  const protocol::State s = AState();
  wire::WireBuffer<protocol::State> b;
  wire::ToWire(s, &b);
  auto bytes = Serialize(&b.sample, sleigh_State_desc, CDR_ENC_VERSION_1, 0x0001);
  EXPECT_THROW(Decode<protocol::State>(bytes.data(), 3), CdrError);                 // no header
  EXPECT_THROW(Decode<protocol::State>(bytes.data(), bytes.size() - 9), CdrError);  // cut short
  auto pl = bytes;
  pl[1] = 0x03;  // PL_CDR_LE: a parameter list, which no sleigh type uses
  EXPECT_THROW(Decode<protocol::State>(pl.data(), pl.size()), CdrError);
  auto long_id = bytes;
  long_id[4] = 200;  // the id's length: past its bound of 63 and past the data
  EXPECT_THROW(Decode<protocol::State>(long_id.data(), long_id.size()), CdrError);
}

}  // namespace
}  // namespace sleigh::record
