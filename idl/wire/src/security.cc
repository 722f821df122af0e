#include "sleigh/wire/security.h"

#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <stdexcept>

namespace sleigh::wire {
namespace {

// The absolute path of `dir`/`name`, or "" when `optional` and it does not exist.
std::string FileIn(const std::string& dir, const char* name, bool optional = false) {
  const std::string path = dir + "/" + name;
  if (access(path.c_str(), F_OK) != 0) {
    if (optional) return "";
    throw std::runtime_error("security directory " + dir + " has no " + name +
                             " (make one with security/sleigh-security.sh add)");
  }
  if (access(path.c_str(), R_OK) != 0) throw std::runtime_error("cannot read " + path);
  char resolved[PATH_MAX];
  if (realpath(path.c_str(), resolved) == nullptr)
    throw std::runtime_error("cannot resolve " + path);
  return resolved;
}

// `path` as a file: URI inside XML text (the characters XML gives meaning to, escaped).
std::string FileUri(const std::string& path) {
  std::string out = "file:";
  for (char c : path) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else
      out += c;
  }
  return out;
}

}  // namespace

SecurityFiles SecurityFilesIn(const std::string& dir) {
  if (dir.empty()) throw std::runtime_error("empty security directory");
  SecurityFiles f;
  f.ca = FileIn(dir, "ca.pem");
  f.cert = FileIn(dir, "cert.pem");
  f.key = FileIn(dir, "key.pem");
  f.governance = FileIn(dir, "governance.p7s");
  f.permissions = FileIn(dir, "permissions.p7s");
  f.crl = FileIn(dir, "crl.pem", /*optional=*/true);
  return f;
}

std::string SecurityConfigXml(const SecurityFiles& f) {
  // The plugin libraries are the defaults (dds_security_auth, _ac, _crypto), which Debian's
  // libddsc finds in its private directory; the Cryptographic section has nothing to set.
  std::string xml =
      "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><Security><Authentication>";
  xml += "<IdentityCA>" + FileUri(f.ca) + "</IdentityCA>";
  xml += "<IdentityCertificate>" + FileUri(f.cert) + "</IdentityCertificate>";
  xml += "<PrivateKey>" + FileUri(f.key) + "</PrivateKey>";
  if (!f.crl.empty()) xml += "<CRL>" + FileUri(f.crl) + "</CRL>";
  xml += "</Authentication><AccessControl>";
  xml += "<PermissionsCA>" + FileUri(f.ca) + "</PermissionsCA>";
  xml += "<Governance>" + FileUri(f.governance) + "</Governance>";
  xml += "<Permissions>" + FileUri(f.permissions) + "</Permissions>";
  xml += "</AccessControl></Security></Domain></CycloneDDS>";
  return xml;
}

}  // namespace sleigh::wire
