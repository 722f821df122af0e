// DDS Security from an identity directory: the files security/sleigh-security.sh makes for one
// participant, turned into the Cyclone XML that enables the three plugins (authentication, access
// control, cryptography) shipped with Debian's libddsc0debian. Users never write that XML.
//
// An identity directory holds (security/README.md):
//   ca.pem           the project CA: identity CA and permissions CA in one
//   cert.pem         this participant's X.509 certificate, signed by the project CA
//   key.pem          its private key
//   governance.p7s   the project's governance document, S/MIME-signed by the CA
//   permissions.p7s  this participant's permissions (its role), S/MIME-signed by the CA
//   crl.pem          optional: the project's certificate revocation list
// The generated XML holds only the Security element, so it is appended to the base configuration
// (the loopback-only one by default) and keeps its interface and discovery settings.
#pragma once

#include <string>

namespace sleigh::wire {

struct SecurityFiles {
  std::string ca, cert, key, governance, permissions, crl;  // absolute paths; crl may be empty
};

// The files of identity directory `dir`. Throws std::runtime_error naming the first one missing
// or unreadable.
SecurityFiles SecurityFilesIn(const std::string& dir);

// <CycloneDDS><Domain id="any"><Security>...</Security></Domain></CycloneDDS> for `files`.
std::string SecurityConfigXml(const SecurityFiles& files);

}  // namespace sleigh::wire
