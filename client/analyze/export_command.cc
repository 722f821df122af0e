// sleigh-analyze export FILE.mcap [--id ID] [--format csv|jsonl|table]: the states of a
// sleigh-record recording, in the columns of `simulate` (and of `sleighctl echo ID --format csv`)
// for one instance, or in the columns every model shares for all of them (those of
// `sleighctl echo --all --format csv`). Periodic angles are wrapped as `simulate` wraps them.
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>

#include "commands.h"
#include "sleigh/cli/table_writer.h"
#include "sleigh/models/model.h"
#include "sleigh/record/mcap_reader.h"
#include "sleigh/record/recording.h"

namespace sleigh::analyze {
namespace {

// Which entries of State::x are periodic angles, from the model catalogue.
std::vector<bool> Periodic(const std::string& model) {
  std::vector<bool> out;
  for (const auto& m : models::Catalogue()) {
    if (m.id != model) continue;
    for (const auto& c : m.q) out.push_back(c.periodic);
    for (const auto& c : m.v) out.push_back(c.periodic);
  }
  return out;
}

std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

// The recording's channel `topic`, checked to carry CDR samples of `type`; nullptr if absent.
const record::McapChannel* Channel(const record::McapReader& r, const std::string& topic,
                                   const std::string& type) {
  const record::McapChannel* c = r.ChannelOf(topic);
  if (c == nullptr) return nullptr;
  const auto s = r.schemas().find(c->schema_id);
  if (c->message_encoding != "cdr" || s == r.schemas().end() || s->second.name != type)
    throw std::runtime_error("'" + r.path() + "': channel " + topic + " does not carry CDR " +
                             type + " samples");
  return c;
}

}  // namespace

std::string ExportCommand(cli::ArgScanner& args) {
  if (args.done()) throw cli::UsageError("export needs a FILE.mcap (written by sleigh-record)");
  const std::string path = args.Next();
  std::string id;
  cli::Format format = cli::Format::kCsv;
  while (!args.done()) {
    const std::string arg = args.Next();
    if (arg == "--id")
      id = args.Value(arg);
    else if (arg == "--format")
      format = cli::ParseFormat(args.Value(arg));
    else
      throw cli::UsageError("export: unknown option '" + arg + "'");
  }
  if (id.empty() && format == cli::Format::kTable)
    throw cli::UsageError("export: --format table needs --id");

  record::McapReader reader(path);
  // First pass: the catalogue entries (names of each instance's state, its model and server).
  std::map<std::string, protocol::InstanceInfo> infos;
  while (auto m = reader.Next()) {
    const record::McapChannel* c =
        Channel(reader, protocol::InstanceInfo::kTopic, "sleigh::InstanceInfo");
    if (c == nullptr || m->channel_id != c->id) continue;
    auto info = record::Decode<protocol::InstanceInfo>(m->data, m->size);
    infos[info.id] = std::move(info);
  }
  if (!id.empty() && infos.count(id) == 0) {
    std::string ids;
    for (const auto& [known, info] : infos) ids += (ids.empty() ? "" : ", ") + known;
    throw cli::UsageError("export: no instance '" + id + "' in '" + path + "' (" +
                          (ids.empty() ? "no catalogue" : ids) + ")");
  }
  if (!reader.complete())
    std::fprintf(
        stderr,
        "sleigh-analyze: warning: '%s' was cut short (its recorder did not close it); read up to "
        "its last complete chunk\n",
        path.c_str());

  reader.Rewind();
  std::string text;
  std::unique_ptr<cli::TableWriter> table;
  std::vector<bool> periodic;
  if (!id.empty()) {
    const protocol::InstanceInfo& info = infos.at(id);
    std::vector<std::string> columns{"t"};
    for (const auto& n : info.StateNames()) columns.push_back(n);
    for (const char* c : {"tau", "lambda", "energy"}) columns.push_back(c);
    table = std::make_unique<cli::TableWriter>(format, columns);
    periodic = Periodic(info.model);
  } else if (format == cli::Format::kCsv) {
    text = "id,server,seq,t,x,y,theta,tau,lambda,energy,mode,status\n";
  }
  std::vector<double> row;
  while (auto m = reader.Next()) {
    const record::McapChannel* c = Channel(reader, protocol::State::kTopic, "sleigh::State");
    if (c == nullptr || m->channel_id != c->id) continue;
    const protocol::State s = record::Decode<protocol::State>(m->data, m->size);
    if (!id.empty() && s.id != id) continue;
    if (table) {
      row.assign(1, s.t);
      for (size_t i = 0; i < s.x.size(); ++i)
        row.push_back(i < periodic.size() && periodic[i] ? models::WrapAngle(s.x[i]) : s.x[i]);
      for (double v : {s.tau, s.lambda, s.energy}) row.push_back(v);
      table->Row(row);
      continue;
    }
    const auto it = infos.find(s.id);
    const std::string server = it == infos.end() ? "" : it->second.server;
    const double pose[3] = {s.x.at(0), s.x.at(1), models::WrapAngle(s.x.at(2))};
    const char* names[] = {"t", "x", "y", "theta", "tau", "lambda", "energy"};
    const double values[] = {s.t, pose[0], pose[1], pose[2], s.tau, s.lambda, s.energy};
    if (format == cli::Format::kCsv) {
      text += s.id + "," + server + "," + std::to_string(s.seq);
      for (double v : values) text += "," + cli::FormatNumber(v, format);
      text +=
          std::string(",") + protocol::ToString(s.mode) + "," + protocol::ToString(s.status) + "\n";
    } else {
      text += "{\"id\":" + Quoted(s.id) + ",\"server\":" + Quoted(server) +
              ",\"seq\":" + std::to_string(s.seq);
      for (size_t i = 0; i < 7; ++i)
        text += std::string(",\"") + names[i] + "\":" + cli::FormatNumber(values[i], format);
      text += std::string(",\"mode\":\"") + protocol::ToString(s.mode) + "\",\"status\":\"" +
              protocol::ToString(s.status) + "\"}\n";
    }
  }
  return table ? table->text() : text;
}

}  // namespace sleigh::analyze
