// sleighd's pieces (core loop, DDS transport, DDS inputs) running on a thread of the test
// process, on real DDS: for tests of the DDS adapters and the client library. The several-process
// tests in tests/e2e/ start the real sleighd instead.
#pragma once

#include <thread>

#include "sleigh/server/dds/dds_inputs.h"
#include "sleigh/server/dds/dds_transport.h"
#include "sleigh/server/server_loop.h"
#include "sleigh/wire/participant.h"

namespace sleigh::testing {

class InProcessServer {
 public:
  // A config without a name runs as "sleighd" (sleighd itself would pick sleighd-<host>-<pid>).
  InProcessServer(const server::ServerConfig& config, int domain)
      : config_(Named(config)),
        participant_(domain),
        transport_(participant_.handle()),
        loop_(config_, transport_),
        inputs_(participant_.handle(), config_.name,
                [this](server::Envelope e) { loop_.Post(std::move(e)); }) {
    loop_.world().SpawnFleet(loop_.Now());
    inputs_.Start();
    thread_ = std::thread([this] { loop_.Run(); });
  }
  ~InProcessServer() {
    loop_.Stop();
    thread_.join();
    inputs_.Stop();
  }

 private:
  static server::ServerConfig Named(server::ServerConfig c) {
    if (c.name.empty()) c.name = "sleighd";
    return c;
  }

  server::ServerConfig config_;
  wire::Participant participant_;
  server::dds::DdsTransport transport_;
  server::ServerLoop loop_;
  server::dds::DdsInputs inputs_;
  std::thread thread_;
};

}  // namespace sleigh::testing
