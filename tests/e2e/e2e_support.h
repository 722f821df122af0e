// Shared pieces of the end-to-end tests: a real sleighd process on the test's DDS domain, and
// sleighctl runs against it.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dds_test_env.h"
#include "process.h"
#include "sleigh/client/client.h"

namespace sleigh::testing {

// sleighd --config <json> --domain <test domain>, started and answering (a List succeeded; of
// the server the config names, if it names one).
class Sleighd {
 public:
  explicit Sleighd(const std::string& config_json);
  Process& process() { return *process_; }

 private:
  TempFile config_;
  std::unique_ptr<Process> process_;
};

// sleighctl --domain <test domain> args...
RunResult Ctl(std::vector<std::string> args);

// A client of the test's domain.
client::ClientOptions TestClientOptions();

// The next sample of `stream` that satisfies `ok`, within `limit`.
template <class T>
std::optional<T> NextWhere(client::Stream<T>& stream, const std::function<bool(const T&)>& ok,
                           std::chrono::milliseconds limit = std::chrono::seconds(5)) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end)
    if (auto v = stream.Next(std::chrono::milliseconds(50)); v && ok(*v)) return v;
  return std::nullopt;
}

// Lines of text.
std::vector<std::string> Lines(const std::string& text);

}  // namespace sleigh::testing
