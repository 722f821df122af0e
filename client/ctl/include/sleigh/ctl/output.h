// How sleighctl prints things: JSON lines (one object per line, numbers as %.10g like
// sleigh-analyze, non-finite as null), CSV, and a table of the fleet for people.
#pragma once

#include <string>
#include <vector>

#include "sleigh/client/types.h"

namespace sleigh::ctl {

// Column names of a state row for this instance: t, the state names, tau, lambda, energy
// (the columns of `sleigh-analyze simulate`).
std::vector<std::string> StateColumns(const client::InstanceInfo& info);
// Periodic coordinates (theta, free rotor angles) wrapped to (-pi, pi], as sleigh-analyze does.
std::vector<double> StateValues(const client::State& s, const client::InstanceInfo& info);

std::string StateJson(const client::State& s, const client::InstanceInfo& info);
std::string StateCsvRow(const client::State& s, const client::InstanceInfo& info);
// --all as CSV: the columns every model shares, and the instance's server.
std::string CommonCsvHeader();
std::string CommonCsvRow(const client::State& s, const std::string& server);

std::string InstanceJson(const client::InstanceInfo& i);
std::string InstanceTable(const std::vector<client::InstanceInfo>& fleet);
// Any stream type (protocol::Streams) with every field, as `sleighctl topic` prints it.
template <class T>
std::string TopicJson(const T& sample);
std::string EventJson(const client::Event& e);
std::string ServerJson(const client::ServerInfo& s);
std::string ControllerJson(const client::ControllerReport& r);
// sleighctl watch: a header line and one line per instance (ends with a newline).
std::string WatchHeader();
std::string WatchRow(const client::State& s, const client::InstanceInfo& info);

}  // namespace sleigh::ctl
