// sleighctl: command-line client of sleighd. See --help.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "commands.h"
#include "sleigh/cli/models_command.h"
#include "sleigh/control/goal_grammar.h"
#include "sleigh/models/params.h"

namespace {

const char* kUsage =
    R"(usage: sleighctl [--domain N] [--server NAME] [--timeout S] [--security DIR] [--key KEY]
                 COMMAND [args]

--key KEY (1..63 characters) makes the command's request idempotent: run again with the same
key after a TIMEOUT (exit 22), it gets the first run's answer and nothing is done twice.

--security DIR joins with DDS Security, as the identity in DIR (security/sleigh-security.sh);
what the commands may do is then its role's (observer, operator, admin).

Every sleighd on the domain shares one fleet: requests for an instance go to the server that
holds it, spawn to the least loaded server (or --on NAME), list/echo/watch show every server's
instances. --server NAME talks to that server only. World control (pause, resume, step, rate)
needs --server NAME when the domain has several servers.

commands:
  models                         the model catalogue as JSON (same as sleigh-analyze models)
  spawn MODEL [--id ID] [--on SERVER] [--param k=v[,k=v]] [--init k=v[,k=v]] [--goal SPEC]
        [--torque-limit T] [--command-timeout S] [--rtol R] [--atol A]
                                 prints the new instance's id
  kill ID
  list [--format table|jsonl]    the fleet as sleigh/instances shows it to a newcomer, with
                                 the server of each instance
  echo ID|--all [--count N] [--duration S] [--format jsonl|csv]
                                 states as they arrive (csv columns: those of sleigh-analyze
                                 simulate; with --all: id,server,seq,t,x,y,theta,tau,lambda,energy,mode,status)
  torque ID VALUE                external torque [N m], held until changed (cancels a goal)
  goal ID SPEC                   server-side goal, e.g. speed:v=0.3 or path:circle:0,0,10
                                 (grammar: none | periodic:... | speed:... | path:line|circle|waypoints:... | well:...)
  reset ID [--init k=v[,k=v]]
  set ID --param k=v[,k=v]       change parameters at run time (physical names; a scaled
                                 set such as eps,K is taken by spawn only)
  pause | resume | step N        world control (step: paused, lockstep or synchronous only;
                                 prints the tick reached)
  rate [--hz HZ] [--rtf R] [--realtime|--afap|--lockstep|--synchronous]
  events [--count N] [--duration S]   the last 64 events, then new ones
  controller ID|--all [--count N] [--duration S]
                                 what the server-side controllers report (plan, measured speed, errors)
  watch [--period S] [--count N] [--duration S]
                                 a live table of every instance, every S seconds (default 1)
  server                         every server's ServerInfo, one JSON line each
  topic NAME [--count N] [--duration S]
                                 any published topic, every field as JSON lines (NAME: state,
                                 instances, events, clock, controller, servers)

Names of parameters and states are those of 'sleighctl models'. Without --count/--duration,
echo and events run until interrupted. echo waits through a pause or a fault (no states then);
it ends with UNKNOWN_INSTANCE when its instance is killed, with TIMEOUT when the server stops
answering.

exit status:
  0   success
  1   failure on this side (DDS could not start, ...)
  2   bad arguments, including values beyond the wire's bounds (ids over 63 characters,
      more than 32 parameters, ...): nothing was sent, DDS was not started
  10+code  the server rejected the request (or it timed out) with a typed error, printed on
      stderr as one line 'sleighctl: error: CODE: message':
      11 UNKNOWN_INSTANCE  12 DUPLICATE_ID    13 UNKNOWN_MODEL  14 INVALID_PARAMETER
      15 INVALID_STATE     16 INVALID_TORQUE  17 TORQUE_LIMIT   18 INVALID_GOAL
      19 NOT_ACTUATED      20 BAD_REQUEST     21 FAULTED        22 TIMEOUT (no answer)
      23 CAPACITY          24 INTERNAL
)";

std::atomic<bool> g_interrupted{false};
extern "C" void OnSignal(int) { g_interrupted = true; }  // only sets the flag the loops poll

}  // namespace

int main(int argc, char** argv) {
  using namespace sleigh;
  ctl::Context context;
  context.interrupted = &g_interrupted;
  cli::ArgScanner args(argc, argv, 1);
  try {
    std::string command;
    while (!args.done()) {
      command = args.Next();
      if (command == "--domain") {
        const long d = cli::ParseCount(command, args.Value(command));
        if (d > 230) throw cli::UsageError("--domain must be in 0..230");
        context.options.domain = static_cast<int>(d);
      } else if (command == "--server") {
        context.options.server = args.Value(command);
      } else if (command == "--key") {
        context.request_key = args.Value(command);
        if (context.request_key.empty() || context.request_key.size() > 63)
          throw cli::UsageError("--key must be 1 to 63 characters");
      } else if (command == "--security") {
        context.options.security_dir = args.Value(command);
      } else if (command == "--timeout") {
        const double s = cli::ParseNumber(command, args.Value(command));
        if (!(s > 0.0 && s <= 3600.0)) throw cli::UsageError("--timeout must be in (0, 3600] s");
        context.options.timeout = std::chrono::milliseconds(static_cast<long>(s * 1000.0));
      } else {
        break;
      }
      command.clear();
    }
    if (command.empty()) throw cli::UsageError("no command (try --help)");
    if (command == "--help" || command == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = OnSignal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    if (command == "models") {
      const std::string out = cli::ModelsCommand(args);
      std::fwrite(out.data(), 1, out.size(), stdout);
    } else if (command == "spawn")
      ctl::Spawn(context, args);
    else if (command == "kill")
      ctl::Kill(context, args);
    else if (command == "list")
      ctl::List(context, args);
    else if (command == "reset")
      ctl::Reset(context, args);
    else if (command == "set")
      ctl::Set(context, args);
    else if (command == "torque")
      ctl::Torque(context, args);
    else if (command == "goal")
      ctl::Goal(context, args);
    else if (command == "pause")
      ctl::Pause(context, args);
    else if (command == "resume")
      ctl::Resume(context, args);
    else if (command == "step")
      ctl::Step(context, args);
    else if (command == "rate")
      ctl::Rate(context, args);
    else if (command == "server")
      ctl::Server(context, args);
    else if (command == "echo")
      ctl::Echo(context, args);
    else if (command == "events")
      ctl::Events(context, args);
    else if (command == "controller")
      ctl::Controller(context, args);
    else if (command == "watch")
      ctl::Watch(context, args);
    else if (command == "topic")
      ctl::Topic(context, args);
    else
      throw cli::UsageError("unknown command '" + command + "' (try --help)");
    return 0;
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "sleighctl: error: %s\n", e.what());
    return 2;
  } catch (const control::GoalSyntaxError& e) {  // a goal or torque that does not parse
    std::fprintf(stderr, "sleighctl: error: %s\n", e.what());
    return 2;
  } catch (const models::ParameterError& e) {  // from the goal grammar's validation
    std::fprintf(stderr, "sleighctl: error: %s\n", e.what());
    return 2;
  } catch (const client::RequestError& e) {
    std::fprintf(stderr, "sleighctl: error: %s\n", e.what());
    return 10 + static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleighctl: error: %s\n", e.what());
    return 1;
  }
}
