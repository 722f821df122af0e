#include "web_json.h"

#include <chrono>

#include "sleigh/json/fields_json.h"

namespace sleigh::web {
namespace {

using json::FieldsJson;
using json::ordered_json;

template <class T>
void AppendArray(std::string* out, const char* name, const std::vector<T>& items) {
  *out += '"';
  *out += name;
  *out += "\":[";
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) *out += ',';
    json::AppendFieldsJson(out, items[i]);
  }
  *out += ']';
}

}  // namespace

std::string CatalogueJson(const std::vector<protocol::InstanceInfo>& catalogue) {
  std::string out = "[";
  for (size_t i = 0; i < catalogue.size(); ++i) {
    if (i > 0) out += ',';
    json::AppendFieldsJson(&out, catalogue[i]);
  }
  return out + "]";
}

std::string EventJson(const protocol::Event& e) { return json::Dump(FieldsJson(e)); }

std::string FrameBodyJson(const std::vector<protocol::State>& states,
                          const std::vector<protocol::Clock>& clocks,
                          const std::vector<protocol::ServerInfo>& servers) {
  std::string out;
  out.reserve(256 * states.size() + 512);
  AppendArray(&out, "states", states);
  out += ',';
  AppendArray(&out, "clocks", clocks);
  out += ',';
  AppendArray(&out, "servers", servers);
  return out;
}

std::string FrameJson(uint64_t seq, double wall, const std::string& body) {
  const auto sent = std::chrono::duration_cast<std::chrono::milliseconds>(
                        std::chrono::system_clock::now().time_since_epoch())
                        .count();
  return "{\"seq\":" + std::to_string(seq) + ",\"wall\":" + json::Dump(json::JsonNum(wall)) +
         ",\"sent\":" + std::to_string(sent) + "," + body + "}";
}

std::string JsonArray(const std::vector<const std::string*>& items) {
  std::string out = "[";
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ',';
    out += *items[i];
  }
  return out + "]";
}

std::string FocusJson(const std::string& id,
                      const std::optional<protocol::ControllerReport>& controller,
                      const std::vector<PlotSample>& samples) {
  ordered_json j;
  j["id"] = id;
  j["controller"] = controller ? FieldsJson(*controller) : ordered_json(nullptr);
  j["samples"] = ordered_json::array();
  for (const auto& p : samples) j["samples"].push_back(FieldsJson(p));
  return json::Dump(j);
}

std::string ErrorJson(protocol::ErrorCode code, const std::string& message, bool sent) {
  ordered_json j;
  j["ok"] = false;
  j["code"] = protocol::ToString(code);
  j["message"] = message;
  j["sent"] = sent;
  return json::Dump(j);
}

}  // namespace sleigh::web
