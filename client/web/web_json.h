// What sleigh-web sends to the browser, as JSON: every protocol type with all of its fields
// through the shared printer (sleigh/json/fields_json.h: the one sleighctl uses), so the page
// reads the same names as `sleighctl topic` prints. Each function returns one line of JSON.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "decimator.h"
#include "sleigh/protocol/codes.h"
#include "sleigh/protocol/types.h"

namespace sleigh::web {

std::string CatalogueJson(const std::vector<protocol::InstanceInfo>& catalogue);
std::string EventJson(const protocol::Event& e);
// "states":[..],"clocks":[..],"servers":[..] (without braces: the frame's body).
std::string FrameBodyJson(const std::vector<protocol::State>& states,
                          const std::vector<protocol::Clock>& clocks,
                          const std::vector<protocol::ServerInfo>& servers);
// {"seq":N,"wall":W,"sent":MS,<body>}: wall [s] since sleigh-web started, sent = the system
// clock in ms since the epoch when the frame was made (the browser measures its age with it).
std::string FrameJson(uint64_t seq, double wall, const std::string& body);
// [a,b,..] of JSON texts.
std::string JsonArray(const std::vector<const std::string*>& items);
// {"id":..,"controller":{..}|null,"samples":[{t,u,omega,tau,energy,speed_error,..}..]}
std::string FocusJson(const std::string& id,
                      const std::optional<protocol::ControllerReport>& controller,
                      const std::vector<PlotSample>& samples);
// {"ok":false,"code":"INVALID_TORQUE","message":"tau: must be finite, got nan","sent":true}:
// a request the server (sent) or this side (not sent: it could not be made) refused.
std::string ErrorJson(protocol::ErrorCode code, const std::string& message, bool sent);

}  // namespace sleigh::web
