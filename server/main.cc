// sleighd: hosts a fleet of simulated sleighs in real time and serves it over DDS.
// Wires the config, the core (ServerLoop on this thread), the DDS adapter and the signals.
// See --help.
#include <pthread.h>
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>

#include "sleigh/server/config_json.h"
#include "sleigh/server/dds/dds_inputs.h"
#include "sleigh/server/dds/dds_transport.h"
#include "sleigh/server/server_loop.h"
#include "sleigh/server/state_dir.h"
#include "sleigh/wire/participant.h"

namespace {

// [s] how long a starting server listens for a live server of its name: every live server
// writes its ServerInfo once a second.
constexpr double kNameCheckWindow = 1.5;

const char* kUsage = R"(usage: sleighd [options]

Hosts a fleet of sleigh simulations stepping in real time and serves it over DDS
(topics sleigh/*; see README). With no --config: the built-in default fleet.

options:
  --config FILE       JSON configuration (fleet, rate, real-time factor, limits, DDS);
                      validated at load, errors name the field
  --domain N          DDS domain id (default 0, or the config's dds.domain)
  --name NAME         server name on the wire, unique in the domain (default: the
                      config's name, else sleighd-<host>-<pid>-<6 random hex digits>);
                      at most 31 characters
  --time-mode MODE    realtime | lockstep | synchronous (default: the config's time_mode,
                      else realtime); lockstep ticks on step requests, synchronous as soon as
                      every registered controller answered (README, "Lockstep")
  --state-dir DIR     crash recovery: checkpoint the fleet into DIR every second (the
                      config's checkpoint_period) and, when DIR holds a checkpoint, start
                      from it instead of the config's fleet (default: the config's
                      state_dir, else none); see server/README.md, "Crash recovery"
  --security DIR      DDS Security: authenticate, encrypt and enforce roles with the identity
                      directory DIR (from security/sleigh-security.sh; default: the config's
                      security.dir, else off); required for anything beyond one trusted host
  --log-level LEVEL   trace | debug | info | warn | error | off (default info)
  --print-config      print the effective fleet and settings, then exit
  -h, --help

DDS configuration: the config's dds.config, else CYCLONEDDS_URI, else a built-in
loopback-only configuration (no traffic leaves localhost).
SIGINT / SIGTERM: clean shutdown (the fleet disappears from sleigh/instances).
exit status: 0 after a clean shutdown, 2 bad arguments or configuration (or a state
directory in use, or a checkpoint that cannot be read or restored), 1 failure
(DDS could not start, the input thread failed, an unexpected error).
)";

struct Options {
  std::string config_path;
  int domain = -1;
  std::string name;
  std::string time_mode;     // empty: the config's
  std::string state_dir;     // empty: the config's
  std::string security_dir;  // empty: the config's
  std::string log_level = "info";
  bool print_config = false;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Options ParseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--config")
      o.config_path = value();
    else if (a == "--domain") {
      const std::string v = value();
      char* end = nullptr;
      const long d = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || d < 0 || d > 230)
        throw UsageError("--domain must be an integer in 0..230");
      o.domain = static_cast<int>(d);
    } else if (a == "--name")
      o.name = value();
    else if (a == "--time-mode")
      o.time_mode = value();
    else if (a == "--state-dir")
      o.state_dir = value();
    else if (a == "--security")
      o.security_dir = value();
    else if (a == "--log-level")
      o.log_level = value();
    else if (a == "--print-config")
      o.print_config = true;
    else
      throw UsageError("unknown option '" + a + "' (try --help)");
  }
  if (spdlog::level::from_str(o.log_level) == spdlog::level::off && o.log_level != "off")
    throw UsageError("--log-level must be trace, debug, info, warn, error or off");
  return o;
}

// A name no other sleighd on this domain has: several servers share one fleet and are told apart
// by name (requests carry it, catalogue entries name their server). Host and process id tell an
// operator which process it is, but they do not make it unique in containers: every container's
// sleighd is PID 1 and host networking gives them one hostname. So 24 random bits follow (two
// servers draw the same with probability 2^-24). The host part is cut so that the whole fits
// the wire's 31: "sleighd-" 8, "-<pid>-<6 hex>" at most 15 (pid_max is at most 2^22).
std::string DefaultServerName() {
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0 || host[0] == '\0') std::strcpy(host, "host");
  for (char* c = host; *c != '\0'; ++c)
    if (*c == '.') *c = '\0';  // the short name
  std::random_device entropy;  // the kernel's or the CPU's generator: differs between containers
  char random_hex[8];
  std::snprintf(random_hex, sizeof random_hex, "%06x",
                static_cast<unsigned>(entropy() & 0xffffffu));
  const std::string tail = "-" + std::to_string(getpid()) + "-" + random_hex;
  const size_t room = 31 - std::string("sleighd-").size() - tail.size();
  return "sleighd-" + std::string(host).substr(0, room) + tail;
}

// A restored world keeps its pace (a `sleighctl rate` before the crash was acknowledged too): it
// wins over the config's and the command line's.
void ApplyPace(const sleigh::server::FleetCheckpoint& c, sleigh::server::ServerConfig* config) {
  using sleigh::protocol::TimeMode;
  config->rate_hz = c.rate_hz;
  config->rtf = c.rtf;
  config->start_paused = c.paused;
  config->as_fast_as_possible = c.time_mode == TimeMode::kAsFastAsPossible;
  config->time_mode = config->as_fast_as_possible ? TimeMode::kRealtime : c.time_mode;
}

void PrintConfig(const sleigh::server::ServerConfig& c) {
  std::printf(
      "name %s, domain %d, %g Hz, rtf %g, %s%s, state every %d ticks\n", c.name.c_str(), c.domain,
      c.rate_hz, c.rtf,
      c.as_fast_as_possible ? "as fast as possible" : sleigh::protocol::ToString(c.time_mode),
      c.start_paused ? ", paused" : "", c.state_decimation);
  if (!c.state_dir.empty())
    std::printf("state dir %s, checkpoint every %g s (a checkpoint there replaces this fleet)\n",
                c.state_dir.c_str(), c.checkpoint_period);
  for (const auto& s : c.fleet)
    std::printf("  %-12s %-14s goal %s\n", s.id.c_str(), s.model.c_str(),
                sleigh::control::GoalKind(s.goal).c_str());
}

// The thread that waits for SIGINT/SIGTERM (blocked in every thread) and stops the loop. Its
// destructor ends and joins it however main is left (a joinable std::thread destroyed would call
// std::terminate): it raises SIGTERM once more with `quitting` set, which the thread takes as
// "return quietly".
class SignalThread {
 public:
  SignalThread(const sigset_t& signals, std::function<void(int)> on_signal)
      : signals_(signals), thread_([this, on_signal = std::move(on_signal)] {
          int sig = 0;
          sigwait(&signals_, &sig);
          if (!quitting_) on_signal(sig);
        }) {}
  ~SignalThread() {
    quitting_ = true;
    kill(getpid(), SIGTERM);  // pending (blocked) if the thread already took a signal and ended
    thread_.join();
  }
  SignalThread(const SignalThread&) = delete;
  SignalThread& operator=(const SignalThread&) = delete;

 private:
  sigset_t signals_;
  std::atomic<bool> quitting_{false};
  std::thread thread_;
};

int Serve(int argc, char** argv) {
  using namespace sleigh;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
  }
  // Signals are only waited for by one thread (below), never handled asynchronously: block them
  // here, before any thread exists, so every thread DDS starts inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  server::ServerConfig config;
  Options options;
  try {
    options = ParseArgs(argc, argv);
    spdlog::set_default_logger(spdlog::stderr_color_mt("sleighd"));
    spdlog::set_level(spdlog::level::from_str(options.log_level));
    spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ %v");
    if (options.config_path.empty()) {
      std::vector<std::string> notes;
      config = server::DefaultConfig(&notes);
      for (const auto& n : notes) spdlog::warn("default fleet: {}", n);
    } else {
      config = server::LoadConfig(options.config_path);
    }
    if (options.domain >= 0) config.domain = options.domain;
    if (!options.name.empty()) config.name = options.name;
    if (!options.time_mode.empty())
      config.time_mode = server::TimeModeOf(options.time_mode, "--time-mode");
    if (!options.state_dir.empty()) config.state_dir = options.state_dir;
    if (!options.security_dir.empty()) config.security_dir = options.security_dir;
    if (config.name.empty()) config.name = DefaultServerName();
    server::Validate(config);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "sleighd: error: %s\n", e.what());
    return 2;
  } catch (const server::ConfigError& e) {
    std::fprintf(stderr, "sleighd: error: %s\n", e.what());
    return 2;
  } catch (const models::ParameterError& e) {
    std::fprintf(stderr, "sleighd: error: %s\n", e.what());
    return 2;
  }
  if (options.print_config) {
    PrintConfig(config);
    return 0;
  }
  // Crash recovery: the state directory is locked for this process, and a checkpoint there is
  // read whole before anything starts; one that cannot be read is refused, never half used.
  std::unique_ptr<server::StateDir> state;
  std::optional<server::FleetCheckpoint> restored;
  if (!config.state_dir.empty()) {
    try {
      state = std::make_unique<server::StateDir>(config.state_dir);
      restored = state->Load();
      if (restored) {
        ApplyPace(*restored, &config);
        try {
          server::Validate(config);
        } catch (const models::ParameterError& e) {
          throw server::CheckpointError(state->checkpoint_path() + ": pace." + e.name() + ": " +
                                        server::Reason(e));
        }
      }
    } catch (const server::CheckpointError& e) {
      std::fprintf(stderr, "sleighd: error: %s\n", e.what());
      return 2;
    }
  }

  try {
    wire::Participant participant(config.domain, config.dds_config, config.security_dir);
    spdlog::info("DDS domain {} ({})", config.domain, participant.config());
    // Names are unique on a domain: a live server of this name refuses this one before it
    // publishes anything (name_check.h); a later collision is an error event.
    if (server::dds::LiveServerNamed(participant.handle(), config.name, kNameCheckWindow)) {
      std::fprintf(stderr,
                   "sleighd: error: name: a server named '%s' is already running on DDS domain %d; "
                   "pick another --name\n",
                   config.name.c_str(), config.domain);
      return 2;
    }
    server::dds::DdsTransport transport(participant.handle());
    transport.WatchName(participant.handle(), config.name);
    server::ServerLoop loop(config, transport);
    try {
      if (restored) {
        loop.world().Restore(*restored, loop.Now());
        spdlog::info("restored {} instances from {} at t = {} s, tick {} (written by '{}')",
                     restored->instances.size(), state->checkpoint_path(),
                     models::FormatValue(restored->sim_time), restored->tick, restored->server);
      } else {
        loop.world().SpawnFleet(loop.Now());
      }
    } catch (const server::CommandError& e) {
      std::fprintf(stderr, "sleighd: error: %s\n", e.what());
      return 2;
    } catch (const server::CheckpointError& e) {
      std::fprintf(stderr, "sleighd: error: %s: %s\n", state->checkpoint_path().c_str(), e.what());
      return 2;
    }
    // Checkpoints: captured on the simulation thread, encoded and written on the writer's.
    std::unique_ptr<server::CheckpointWriter> writer;
    if (state) {
      writer = std::make_unique<server::CheckpointWriter>(
          *state, [](const std::string& m) { spdlog::error("{}", m); });
      loop.SetCheckpointSink(
          config.checkpoint_period,
          [w = writer.get()](server::FleetCheckpoint c) { w->Offer(std::move(c)); });
      spdlog::info("checkpoints every {} s into {}", config.checkpoint_period,
                   state->checkpoint_path());
    }
    // A failed input thread stops the loop: a server that cannot read commands must not go on.
    std::mutex failure_mu;
    std::string input_failure;
    server::dds::DdsInputs inputs(
        participant.handle(), config.name, [&loop](server::Envelope e) { loop.Post(std::move(e)); },
        [&](const std::string& reason) {
          {
            std::lock_guard<std::mutex> lock(failure_mu);
            input_failure = reason;
          }
          loop.Stop();
        });
    const SignalThread signal_thread(signals, [&loop](int sig) {
      spdlog::info("{}: shutting down", sig == SIGINT ? "SIGINT" : "SIGTERM");
      loop.Stop();
    });
    inputs.Start();
    spdlog::info("{} serving {} instances at {} Hz, rtf {}", config.name,
                 loop.world().fleet().size(), config.rate_hz, config.rtf);
    loop.Run();
    inputs.Stop();
    if (writer) {
      writer->Stop();  // writes the last checkpoint, taken as the loop stopped
      const auto s = writer->stats();
      spdlog::info(
          "checkpoints: {} written ({} replaced before written, {} failed), longest write {:.1f} "
          "ms, {} bytes",
          s.written, s.dropped, s.failed, 1e3 * s.max_seconds, s.last_bytes);
    }
    if (transport.write_failures() > 0)
      spdlog::warn("{} DDS writes failed during the run", transport.write_failures());
    std::lock_guard<std::mutex> lock(failure_mu);
    if (!input_failure.empty()) {
      spdlog::error("stopped: {}", input_failure);
      return 1;
    }
    spdlog::info("stopped cleanly");
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

}  // namespace

// The one catch-all: whatever escapes is one line on stderr and status 1, never std::terminate.
int main(int argc, char** argv) {
  try {
    return Serve(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleighd: error: unexpected: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "sleighd: error: unexpected exception\n");
  }
  return 1;
}
