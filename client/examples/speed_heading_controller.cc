// An external controller: another process drives one sleighd instance with the dissertation's
// speed + heading law, computed here with the same library code the server uses
// (control::MakeController), and commands the torque over sleigh/torque.
//
//   sleigh-speed-controller --id ID [--goal speed:v=0.2[,heading=0]] [--domain N] [--security DIR]
//   [--lease S]
//                           [--duration S] [--report S] [--lockstep] [--record FILE] [--until-seq
//                           N]
//
// Loop: every State sample of the instance (one per server tick) -> Update(t, x) at the tick
// boundary -> tau = Torque(t + dt/2, x) -> TorqueCommand answering that sample. The server holds
// the torque over the next tick [t, t + dt] (zero-order hold); evaluating the law at the middle
// of that interval removes the half-tick phase lag a hold adds to the sin/cos term, so the
// result matches the server-side controller (continuous inside the right-hand side) closely.
// dt is taken from consecutive samples. Every --report seconds (wall) a JSON line with the
// controller's status goes to stdout. SIGINT/SIGTERM: stop (the server then zeroes the torque).
//
// --lockstep registers this process as the instance's lockstep controller (after its torque
// writer exists), so that a lockstep or synchronous world waits for its answers; it unregisters
// on the way out. A state seen again (the server re-publishes unanswered states) is answered
// again with the same torque, without feeding the law twice. --record FILE writes every new
// state it answered as one line of hexadecimal floats (%a: exact, so two runs can be compared
// byte for byte): seq t x = [q; v] tau lambda energy, then the torque it answered with. --until-seq
// N: stop after answering the state with seq N.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "sleigh/cli/args.h"
#include "sleigh/client/client.h"
#include "sleigh/control/controller.h"
#include "sleigh/control/goal_grammar.h"
#include "sleigh/models/model.h"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop = true; }

// A JSON number, or null when not measured yet.
std::string Json(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// One state as exact hexadecimal floats, for byte-for-byte comparisons of runs.
std::string Record(const sleigh::client::State& s, double answer) {
  std::string line = std::to_string(s.seq);
  auto add = [&](double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, " %a", v);
    line += buf;
  };
  add(s.t);
  for (double v : s.x) add(v);
  for (double v : {s.tau, s.lambda, s.energy, answer}) add(v);
  return line;
}

std::chrono::steady_clock::duration Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sleigh;
  using namespace std::chrono;
  std::string id, goal_text = "speed:v=0.2";
  client::ClientOptions options;
  double lease = 0.5, duration_s = -1.0, report = 1.0;
  bool lockstep = false;
  std::string record_path;
  long until_seq = -1;
  try {
    cli::ArgScanner args(argc, argv, 1);
    while (!args.done()) {
      const std::string a = args.Next();
      if (a == "--id")
        id = args.Value(a);
      else if (a == "--goal")
        goal_text = args.Value(a);
      else if (a == "--domain")
        options.domain = static_cast<int>(cli::ParseCount(a, args.Value(a)));
      else if (a == "--security")
        options.security_dir = args.Value(a);
      else if (a == "--lease")
        lease = cli::ParseNumber(a, args.Value(a));
      else if (a == "--duration")
        duration_s = cli::ParseNumber(a, args.Value(a));
      else if (a == "--report")
        report = cli::ParseNumber(a, args.Value(a));
      else if (a == "--lockstep")
        lockstep = true;
      else if (a == "--record")
        record_path = args.Value(a);
      else if (a == "--until-seq")
        until_seq = cli::ParseCount(a, args.Value(a));
      else
        throw cli::UsageError("unknown option '" + a + "'");
    }
    if (id.empty()) throw cli::UsageError("--id ID is required");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-speed-controller: error: %s\n", e.what());
    return 2;
  }
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  try {
    const control::Goal goal = control::ParseGoal(goal_text);
    client::Client c(options);
    c.List();  // a server answers
    const auto info = c.Info(id, options.timeout);
    if (!info)
      throw client::RequestError(client::ErrorCode::kUnknownInstance,
                                 "id: no instance '" + id + "'");
    // The same model and controller the server would build for this goal.
    const auto model = models::MakeModel(info->model, info->params);
    auto states = c.SubscribeState(id);
    auto torque = c.MakeTorqueWriter(id, lease);
    std::ofstream record;
    if (!record_path.empty()) {
      record.open(record_path);
      if (!record) throw cli::UsageError("--record: cannot write '" + record_path + "'");
    }
    if (lockstep) c.RegisterController(id);
    // Unregisters however the loop is left (a killed process is dropped after its lease instead).
    struct Unregister {
      client::Client& c;
      const std::string& id;
      bool on;
      ~Unregister() {
        if (!on) return;
        try {
          c.UnregisterController(id);
        } catch (const std::exception&) {  // the server may be gone; nothing to undo then
        }
      }
    } unregister{c, id, lockstep};
    std::unique_ptr<control::Controller> controller;
    double last_t = std::nan("");
    double dt = 0.0;
    bool answered_any = false;
    uint64_t last_seq = 0;
    double last_tau = 0.0;
    const auto start = steady_clock::now();
    auto next_report = start;
    while (!g_stop) {
      if (duration_s >= 0.0 && steady_clock::now() - start >= Seconds(duration_s)) break;
      auto s = states->Next(milliseconds(100));
      if (!s) {
        torque->AssertAlive();  // paused world: no states, still here
        continue;
      }
      if (s->status != client::InstanceStatus::kRunning)
        throw std::runtime_error("instance '" + id + "' is in FAULT");
      if (answered_any &&
          s->seq == last_seq) {  // re-published: the barrier lost our answer or the state
        torque->Send(last_tau, s->seq);
        continue;
      }
      if (answered_any && s->seq < last_seq) continue;  // an old sample
      if (!controller) controller = control::MakeController(*model, goal, s->t);
      if (std::isfinite(last_t) && s->t > last_t) dt = s->t - last_t;
      last_t = s->t;
      controller->Update(s->t, s->x.data());
      last_tau = controller->Torque(s->t + 0.5 * dt, s->x.data());
      torque->Send(last_tau, s->seq);
      answered_any = true;
      last_seq = s->seq;
      if (record.is_open()) record << Record(*s, last_tau) << '\n';
      if (until_seq >= 0 && s->seq >= static_cast<uint64_t>(until_seq)) break;
      if (report > 0.0 && steady_clock::now() >= next_report) {
        next_report += Seconds(report);
        const control::ControllerStatus st = controller->Status();
        std::printf(
            "{\"t\":%.6f,\"measured_speed\":%s,\"speed_error\":%s,\"heading_error\":%s,\"A\":%s,"
            "\"converged\":%s}\n",
            s->t, Json(st.measured_speed).c_str(), Json(st.speed_error).c_str(),
            Json(st.heading_error).c_str(), Json(st.A).c_str(), st.converged ? "true" : "false");
        std::fflush(stdout);
      }
    }
    return 0;
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "sleigh-speed-controller: error: %s\n", e.what());
    return 2;
  } catch (const control::GoalSyntaxError& e) {  // a goal or torque that does not parse
    std::fprintf(stderr, "sleigh-speed-controller: error: %s\n", e.what());
    return 2;
  } catch (const models::ParameterError& e) {
    std::fprintf(stderr, "sleigh-speed-controller: error: %s\n", e.what());
    return 2;
  } catch (const client::RequestError& e) {
    std::fprintf(stderr, "sleigh-speed-controller: error: %s\n", e.what());
    return 10 + static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-speed-controller: error: %s\n", e.what());
    return 1;
  }
}
