#include "e2e_support.h"

#include <nlohmann/json.hpp>

#include <sstream>
#include <stdexcept>
#include <thread>

namespace sleigh::testing {

Sleighd::Sleighd(const std::string& config_json) : config_(config_json) {
  process_ = std::make_unique<Process>(std::vector<std::string>{
      Bin("sleighd"), "--config", config_.path(), "--domain", std::to_string(TestDomain()),
      "--log-level", getenv("SLEIGH_E2E_LOG") ? getenv("SLEIGH_E2E_LOG") : "info"});
  // Up when it answers a request (discovery on loopback takes well under a second); when the
  // config names the server, that server must answer (other servers may share the domain).
  client::ClientOptions o = TestClientOptions();
  o.timeout = std::chrono::seconds(10);
  const auto config = nlohmann::json::parse(config_json);
  if (config.contains("name")) o.server = config["name"].get<std::string>();
  client::Client probe(o);
  try {
    probe.List();
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("sleighd did not come up: ") + e.what() +
                             "; its log: " + process_->err());
  }
}

RunResult Ctl(std::vector<std::string> args) {
  std::vector<std::string> argv{Bin("sleighctl"), "--domain", std::to_string(TestDomain())};
  argv.insert(argv.end(), args.begin(), args.end());
  return Run(argv);
}

client::ClientOptions TestClientOptions() {
  client::ClientOptions o;
  o.domain = TestDomain();
  o.timeout = std::chrono::seconds(5);
  return o;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

}  // namespace sleigh::testing
