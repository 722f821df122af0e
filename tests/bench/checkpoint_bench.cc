// What crash recovery costs, without DDS: a world of N viscous instances (a third on a speed
// goal, a third on an open-loop goal, a third free), and for it the time of
//   capture   World::Capture on the simulation thread (the only part the ticks wait for),
//   encode    the JSON text (writer thread),
//   write     StateDir::Write: tmp file, fsync, rename, fsync of the directory (writer thread),
//   load      read + decode at start, and restore: every instance built and planned again.
// Prints one JSON line per N. Usage: sleigh-checkpoint-bench [DIR] [N...] (default /tmp, 100 1000).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_util.h"
#include "sleigh/server/checkpoint_json.h"
#include "sleigh/server/state_dir.h"
#include "sleigh/server/world.h"

namespace {

using namespace sleigh;

class NullTransport : public server::Transport {
 public:
  void PublishState(const server::StateView&) override {}
  void PublishInstance(const protocol::InstanceInfo&) override {}
  void RemoveInstance(const std::string&) override {}
  void PublishControllerStatus(const std::string&, double,
                               const control::ControllerStatus&) override {}
  void PublishClock(const protocol::Clock&) override {}
  void PublishEvent(const protocol::Event&) override {}
  void Publish(const protocol::Record&) override {}
  void Reply(const server::RequestOrigin&, const protocol::Reply&) override {}
};

void Fleet(server::World& world, int n) {
  for (int i = 0; i < n; ++i) {
    server::InstanceSpec s;
    s.id = "v" + std::to_string(i);
    s.model = "viscous";
    if (i % 3 == 0) s.goal = control::SpeedHeadingGoal{0.2};
    if (i % 3 == 1) s.goal = control::PeriodicGoal{{1.5, 2.0}};
    world.Handle(server::SpawnCommand{s}, std::nullopt, 0.0);
  }
  for (int k = 0; k < 10; ++k) world.Tick(0.01, 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string base = argc > 1 ? argv[1] : "/tmp";
  std::vector<int> sizes;
  for (int i = 2; i < argc; ++i) sizes.push_back(std::stoi(argv[i]));
  if (sizes.empty()) sizes = {100, 1000};
  const std::string dir = base + "/sleigh-checkpoint-bench-" + std::to_string(getpid());
  for (int n : sizes) {
    server::ServerConfig config;
    NullTransport transport;
    server::World world(config, transport);
    Fleet(world, n);
    server::FleetCheckpoint c;
    const double capture = bench::MedianSeconds(21, [&] { c = world.Capture(); });
    std::string text;
    const double encode = bench::MedianSeconds(11, [&] { text = server::EncodeCheckpoint(c); });
    double write = 0.0, load = 0.0, restore = 0.0;
    {
      server::StateDir state(dir);
      write = bench::MedianSeconds(11, [&] { state.Write(text); });
      std::optional<server::FleetCheckpoint> back;
      load = bench::MedianSeconds(5, [&] { back = state.Load(); });
      restore = bench::MedianSeconds(3, [&] {
        NullTransport t;
        server::World restored(config, t);
        restored.Restore(*back, 0.0);
      });
    }
    std::filesystem::remove_all(dir);
    std::printf("%s\n", nlohmann::json{{"instances", n},
                                       {"bytes", text.size()},
                                       {"capture_ms", 1e3 * capture},
                                       {"encode_ms", 1e3 * encode},
                                       {"write_fsync_rename_ms", 1e3 * write},
                                       {"load_ms", 1e3 * load},
                                       {"restore_ms", 1e3 * restore}}
                            .dump()
                            .c_str());
  }
  return 0;
}
