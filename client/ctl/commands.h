// The subcommands of sleighctl. Each parses its own arguments (cli::UsageError for bad ones,
// before anything is sent), talks to sleighd through the client library (client::RequestError
// for a rejected request or a timeout) and prints its result on stdout.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>

#include "sleigh/cli/args.h"
#include "sleigh/client/client.h"

namespace sleigh::ctl {

// Shared by the commands: the client is made on first use (so `models` and usage errors never
// start DDS); `interrupted` is set by SIGINT/SIGTERM.
struct Context {
  client::ClientOptions options;
  std::string request_key;  // --key: the idempotency key of the command's request
  std::unique_ptr<client::Client> client;
  const std::atomic<bool>* interrupted = nullptr;
  client::Client& Client() {
    if (!client) {
      client = std::make_unique<client::Client>(options);
      if (!request_key.empty()) client->SetRequestKey(request_key);
    }
    return *client;
  }
};

void Spawn(Context& c, cli::ArgScanner& args);
void Kill(Context& c, cli::ArgScanner& args);
void List(Context& c, cli::ArgScanner& args);
void Reset(Context& c, cli::ArgScanner& args);
void Set(Context& c, cli::ArgScanner& args);
void Torque(Context& c, cli::ArgScanner& args);
void Goal(Context& c, cli::ArgScanner& args);
void Pause(Context& c, cli::ArgScanner& args);
void Resume(Context& c, cli::ArgScanner& args);
void Step(Context& c, cli::ArgScanner& args);
void Rate(Context& c, cli::ArgScanner& args);
void Server(Context& c, cli::ArgScanner& args);
void Echo(Context& c, cli::ArgScanner& args);
void Events(Context& c, cli::ArgScanner& args);
void Controller(Context& c, cli::ArgScanner& args);
void Watch(Context& c, cli::ArgScanner& args);
// Any topic of the protocol's stream types by name, every field as JSON lines.
void Topic(Context& c, cli::ArgScanner& args);
std::string TopicNames();  // "state, instances, events, clock, controller, servers"

// A number that may be NaN or infinite (the server decides what it accepts).
double ParseAnyNumber(const std::string& what, const std::string& text);

// The client library's own checks (IDL bounds: id length, parameter count, ...) run on the
// arguments before the client exists: a failure is a usage error (exit 2, nothing started).
template <class Check>
void CheckArgs(Check check) {
  try {
    check();
  } catch (const client::RequestError& e) {
    throw cli::UsageError(e.message());
  }
}

}  // namespace sleigh::ctl
