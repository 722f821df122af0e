// sleigh-test-forge DOMAIN IDENTITY_DIR|none ID...: forges one catalogue entry per ID on
// sleigh/instances ("ID is held by server 'ghost'"), as anyone but a server would, and keeps
// writing them for 4 s (so that a server that discovers the writer late still gets them).
//
// e2e.Security runs it with identities that must not be heard: a project admin (whose
// permissions do not let it write the catalogue: its own access control refuses the writer,
// exit 3), a server certificate from another CA (its writer is made, its samples reach no
// project participant), and no security at all. A server that took such an entry would refuse
// to spawn ID (DUPLICATE_ID: "held by server 'ghost'"); the test spawns every ID afterwards.
// Exit 0: written; 3: writer refused (DDS's reason on stderr); 1: other failure.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "sleigh/protocol/types.h"
#include "sleigh/wire/participant.h"
#include "sleigh/wire/topics.h"
#include "sleigh/wire/translate.h"

int main(int argc, char** argv) {
  using namespace sleigh;
  if (argc < 4) {
    std::fprintf(stderr, "usage: sleigh-test-forge DOMAIN IDENTITY_DIR|none ID...\n");
    return 1;
  }
  try {
    const std::string identity = argv[2];
    wire::Participant participant(std::atoi(argv[1]), "", identity == "none" ? "" : identity);
    const dds_entity_t topic =
        wire::MakeTopic(participant.handle(), wire::Topic::kInstances, &sleigh_InstanceInfo_desc);
    auto qos = wire::MakeQos(wire::Topic::kInstances, wire::Endpoint::kWriter);
    const dds_entity_t writer = dds_create_writer(participant.handle(), topic, qos.get(), nullptr);
    if (writer < 0) {
      std::fprintf(stderr, "writer refused: %s\n", wire::DdsError(writer).c_str());
      return 3;
    }
    std::vector<wire::WireBuffer<protocol::InstanceInfo>> samples(argc - 3);
    for (int i = 3; i < argc; ++i) {
      protocol::InstanceInfo info;
      info.id = argv[i];
      info.model = "viscous";
      info.server = "ghost";
      wire::ToWire(info, &samples[i - 3]);
    }
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(4);
    int written = 0;
    while (std::chrono::steady_clock::now() < end) {
      for (auto& s : samples) written += dds_write(writer, &s.sample) == DDS_RETCODE_OK;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    std::printf("written: %d\n", written);
    return written > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-test-forge: %s\n", e.what());
    return 1;
  }
}
