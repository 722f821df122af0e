// Fuzz target: sleighd's configuration file (server/json, sleigh/server/config_json.h), from the
// JSON text to a validated ServerConfig with every fleet entry built once (ParseConfig runs
// CheckFleet). Input: the file's bytes.
// Findings: a sanitizer report, or any exception but ConfigError: sleighd turns ConfigError into
// "exit 2 naming the field"; anything else leaves main as an unexpected error (exit 1).
#include <cstdint>
#include <string>

#include "sleigh/server/config_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)sleigh::server::ParseConfig(text, "/nonexistent");
  } catch (const sleigh::server::ConfigError&) {
  }
  return 0;
}
