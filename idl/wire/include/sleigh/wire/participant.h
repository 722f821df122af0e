// Joining a DDS domain with localhost-only discovery unless told otherwise.
//
// Which Cyclone configuration a process uses, in order:
//   1. an explicit config URI (sleighd --config's "dds.config", a file path or file:// URI);
//   2. the CYCLONEDDS_URI environment variable, when set and not empty;
//   3. the built-in copy of server/config/cyclonedds-loopback.xml (loopback only, unicast
//      discovery to 127.0.0.1), so no program of ours ever talks beyond localhost by default.
// With a security directory (sleighd --security DIR, ClientOptions::security_dir), the Security
// element generated from its files (security.h) is appended to that configuration: the interface
// and discovery settings stay, DDS Security is switched on.
#pragma once

#include <dds/dds.h>

#include <string>

namespace sleigh::wire {

// The XML of server/config/cyclonedds-loopback.xml, compiled in.
const char* BuiltInLoopbackConfig();

// A domain participant (and the domain, when this process created it with a config string).
// Deleting it deletes every reader, writer and waitset made from it.
class Participant {
 public:
  // Throws std::runtime_error with DDS's reason on failure.
  explicit Participant(int domain, const std::string& config_uri = "",
                       const std::string& security_dir = "");
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return handle_; }
  const std::string& config() const { return config_; }  // where the configuration came from
  bool secure() const { return secure_; }

 private:
  dds_entity_t domain_ = 0;  // 0 when the domain came from CYCLONEDDS_URI
  dds_entity_t handle_ = 0;
  std::string config_;
  bool secure_ = false;
};

// "DDS_RETCODE_..." text of a negative return code.
std::string DdsError(dds_return_t rc);

}  // namespace sleigh::wire
