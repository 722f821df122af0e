// Writes the wire target's seed corpus: one file per representative sample of each topic,
// serialized as a writer sends it (the translation of sleigh/wire/translate.h, then Cyclone's
// serializer), prefixed with the topic byte of wire_topics.h.
// Usage: make_wire_seeds DIR   (run.sh does not need it: the seeds are kept in corpus/wire)
#include <cstdio>
#include <fstream>
#include <string>

#include <dds/ddsi/ddsi_cdrstream.h>

#include "cdr_sample.h"
#include "sleigh/control/goal_grammar.h"
#include "sleigh/wire/translate.h"
#include "wire_topics.h"

namespace {

namespace wire = sleigh::wire;
namespace protocol = sleigh::protocol;
using sleigh::fuzz::CdrType;

std::string g_dir;

void Save(int topic, const std::string& label, const void* sample) {
  const CdrType type(sleigh::fuzz::kWireTopics[topic].desc);
  const uint32_t version =
      dds_stream_minimum_xcdr_version(sleigh::fuzz::kWireTopics[topic].desc->m_ops);
  std::vector<uint8_t> bytes = type.Write(sample, version);
  bytes.insert(bytes.begin(), static_cast<uint8_t>(topic));
  const std::string path = g_dir + "/" + sleigh::fuzz::kWireTopics[topic].name + "-" + label;
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

void SaveRequest(const std::string& label, const protocol::Request& r) {
  wire::RequestBuffer buffer;
  wire::ToWire(r, &buffer);
  sleigh_Request sample{};
  sample.seq = 7;
  wire::CopyBounded(sample.server, "lab");
  sample.body = buffer.body;
  Save(0, label, &sample);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_wire_seeds DIR\n");
    return 2;
  }
  g_dir = argv[1];
  using sleigh::control::ParseGoal;

  protocol::SpawnRequest spawn;
  spawn.spec.id = "v1";
  spawn.spec.model = "viscous";
  spawn.spec.params = {{"c", 1.0}, {"m", 2.0}};
  spawn.spec.init = {{"u", 0.1}};
  spawn.spec.torque_limit = 5.0;
  spawn.spec.goal = ParseGoal("speed:v=0.3,heading=1.57");
  SaveRequest("spawn", spawn);
  SaveRequest("kill", protocol::KillRequest{"v1"});
  SaveRequest("reset", protocol::ResetRequest{"v1", {{"u", 0.2}}});
  SaveRequest("set-params", protocol::SetParamsRequest{"v1", {{"c", 0.5}}});
  SaveRequest("pause", protocol::PauseRequest{});
  SaveRequest("resume", protocol::ResumeRequest{});
  SaveRequest("step", protocol::StepRequest{3});
  SaveRequest("rate", protocol::SetRateRequest{100.0, 1.0, protocol::TimeMode::kRealtime});
  SaveRequest("list", protocol::ListRequest{});
  SaveRequest("torque", protocol::TorqueRequest{"v1", 0.5});
  SaveRequest("goal-path",
              protocol::GoalRequest{"v1", ParseGoal("path:waypoints:0,0;2,1;4,0,v=0.2,end=hold")});
  SaveRequest("goal-circle", protocol::GoalRequest{"v1", ParseGoal("path:circle:0,0,2,cw=1")});
  SaveRequest("goal-well", protocol::GoalRequest{"v1", ParseGoal("well:to=0,A=100")});
  SaveRequest("register", protocol::RegisterControllerRequest{"v1"});
  SaveRequest("unregister", protocol::UnregisterControllerRequest{"v1"});

  const sleigh_TorqueCommand torque = wire::ToWire(protocol::TorqueSample{"v1", 0.25});
  Save(1, "v1", &torque);

  wire::GoalBuffer goal;
  wire::ToWire(protocol::GoalRequest{"v1", ParseGoal("periodic:A=2,Omega=1,phase=cos")}, &goal);
  Save(2, "periodic", &goal.sample);
  wire::GoalBuffer line;
  wire::ToWire(protocol::GoalRequest{"v1", ParseGoal("path:line:0,0,0.5,v=0.1")}, &line);
  Save(2, "line", &line.sample);

  protocol::InstanceInfo info;
  info.id = "v1";
  info.model = "two_link";
  info.server = "lab";
  info.params = {{"m", 1.0}};
  info.shape_names = {"phi"};
  info.velocity_names = {"u", "omega", "phi_dot"};
  wire::WireBuffer<protocol::InstanceInfo> info_buffer;
  wire::ToWire(info, &info_buffer);
  Save(3, "v1", &info_buffer.sample);

  protocol::Reply reply;
  reply.server = "lab";
  reply.ids = {"v1", "v2"};
  wire::ReplyBuffer reply_buffer;
  wire::ToWire(reply, &reply_buffer);
  Save(4, "list", &reply_buffer.sample);

  protocol::State state;
  state.id = "v1";
  state.x = {0.0, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
  state.nq = 4;
  wire::WireBuffer<protocol::State> state_buffer;
  wire::ToWire(state, &state_buffer);
  Save(5, "v1", &state_buffer.sample);

  protocol::Event event;
  event.server = "lab";
  event.id = "v1";
  event.text = "spawned";
  wire::WireBuffer<protocol::Event> event_buffer;
  wire::ToWire(event, &event_buffer);
  Save(6, "spawned", &event_buffer.sample);

  protocol::Clock clock;
  clock.server = "lab";
  clock.rate_hz = 100.0;
  wire::WireBuffer<protocol::Clock> clock_buffer;
  wire::ToWire(clock, &clock_buffer);
  Save(7, "lab", &clock_buffer.sample);

  protocol::ControllerReport report;
  report.id = "v1";
  report.status.plan = {{"A", 2.0}, {"Omega", 1.0}};
  wire::WireBuffer<protocol::ControllerReport> report_buffer;
  wire::ToWire(report, &report_buffer);
  Save(8, "v1", &report_buffer.sample);

  protocol::ServerInfo server;
  server.name = "lab";
  server.models = {"viscous", "two_link"};
  wire::WireBuffer<protocol::ServerInfo> server_buffer;
  wire::ToWire(server, &server_buffer);
  Save(9, "lab", &server_buffer.sample);
  return 0;
}
