#include "sleigh/wire/participant.h"

#include <cstdlib>
#include <stdexcept>

#include "sleigh/wire/security.h"

namespace sleigh::wire {

std::string DdsError(dds_return_t rc) { return dds_strretcode(rc); }

Participant::Participant(int domain, const std::string& config_uri,
                         const std::string& security_dir) {
  if (domain < 0 || domain > 230) throw std::runtime_error("DDS domain must be in 0..230");
  const char* env = std::getenv("CYCLONEDDS_URI");
  std::string config;
  if (!config_uri.empty()) {
    config = config_uri.rfind("file://", 0) == 0 || config_uri[0] == '<' ? config_uri
                                                                         : "file://" + config_uri;
    config_ = config;
  } else if (env != nullptr && env[0] != '\0') {
    config_ = std::string("CYCLONEDDS_URI=") + env;
    if (!security_dir.empty()) config = env;  // the domain is then made here, with security added
  } else {
    config = BuiltInLoopbackConfig();
    config_ = "built-in loopback-only configuration";
  }
  if (!security_dir.empty()) {
    config += "," + SecurityConfigXml(SecurityFilesIn(security_dir));
    config_ += ", DDS Security from " + security_dir;
    secure_ = true;
  }
  if (!config.empty()) {
    const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(domain), config.c_str());
    if (d > 0)
      domain_ = d;
    else if (d != DDS_RETCODE_PRECONDITION_NOT_MET)  // not: already created by this process
      throw std::runtime_error("cannot create DDS domain " + std::to_string(domain) + " (" +
                               config_ + "): " + DdsError(d));
  }
  handle_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (handle_ < 0) {
    const dds_return_t rc = handle_;
    if (domain_ > 0) dds_delete(domain_);
    throw std::runtime_error("cannot create DDS participant on domain " + std::to_string(domain) +
                             " (" + config_ + "): " + DdsError(rc));
  }
}

Participant::~Participant() {
  dds_delete(handle_);
  if (domain_ > 0) dds_delete(domain_);
}

}  // namespace sleigh::wire
