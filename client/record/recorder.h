// sleigh-record's DDS side: one reader per chosen topic, each with its topic's QoS
// (wire::MakeQos) and a deeper history, whose samples are taken as serialized data
// (dds_takecdr: the CDR bytes the writer sent, never decoded) and handed to an McapWriter, one
// channel per topic (the layout: sleigh/record/recording.h).
//
// One thread does it all: it sleeps on a waitset of the readers' read conditions (at most
// kWake), takes everything there is, stamps each batch with one log time, and ticks the writer
// so that no chunk stays open longer than its period. The readers' histories hold what arrives
// while the thread compresses or writes a chunk.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "recorded_topics.h"
#include "sleigh/record/mcap_writer.h"
#include "sleigh/wire/participant.h"

namespace sleigh::record {

// Per instance kept by a reader while the recorder is busy: stream topics (state, clock,
// controller) at 100 Hz are 0.64 s of samples.
inline constexpr int kStreamDepth = 64;
// Catalogue entries, torque and goal commands (reliable, keep-last 1 for their users): updates
// of one instance kept until taken.
inline constexpr int kCommandDepth = 16;
// Longest sleep between two looks at the readers and the chunk clock.
inline constexpr std::chrono::milliseconds kWake{50};

struct RecorderProgress {
  double elapsed = 0.0;                       // [s] since recording began
  uint64_t received = 0;                      // messages handed to the writer
  McapWriter::Stats written;                  // what is in the file
  uint64_t lost = 0;                          // samples DDS reported lost or rejected (all readers)
  std::map<std::string, uint64_t> per_topic;  // received, by channel topic
};

class Recorder {
 public:
  // Joins `domain`, makes one channel and one reader per topic in `topics` (RecordedTopic short
  // names). Throws std::runtime_error when DDS refuses.
  Recorder(int domain, const std::vector<const RecordedTopic*>& topics, McapWriter& writer);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Records until `stop` is set or `duration` seconds have passed (< 0: no limit), calling
  // `progress` every `progress_period` seconds (<= 0: never). Then takes what is left and closes
  // the writer. A failed write throws (the file keeps its complete chunks).
  void Run(const std::atomic<bool>& stop, double duration, double progress_period,
           const std::function<void(const RecorderProgress&)>& progress);
  const RecorderProgress& totals() const { return totals_; }

 private:
  struct Reader {
    const RecordedTopic* topic;
    dds_entity_t reader;
    uint16_t channel;
    uint64_t received = 0;
  };
  void Take(Reader& r);
  void TakeCatalogue(Reader& r);
  uint64_t Now();  // [ns] since the Unix epoch, never decreasing
  uint64_t Lost() const;

  McapWriter& writer_;
  wire::Participant participant_;
  dds_entity_t waitset_ = 0;
  std::vector<Reader> readers_;
  uint16_t disposed_channel_ = 0, no_writers_channel_ = 0;
  // The last sample of every catalogue entry, so that its leaving can be recorded with it.
  std::map<dds_instance_handle_t, std::vector<uint8_t>> last_entry_;
  uint64_t last_time_ = 0;
  RecorderProgress totals_;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace sleigh::record
