// The state directory of sleighd's crash recovery (sleighd --state-dir DIR, config state_dir):
//
//   DIR/fleet.json      the last complete checkpoint (checkpoint_json.h)
//   DIR/fleet.json.tmp  the checkpoint being written; never read (a leftover is removed at start)
//   DIR/lock            flock()ed by the one sleighd that uses DIR, with its pid inside
//
// A write is atomic and durable: the whole text goes to fleet.json.tmp, fsync(), rename() over
// fleet.json (atomic on POSIX file systems), then fsync() of DIR so that the rename itself
// survives a power cut. A process killed at any moment (SIGKILL, a crash) leaves fleet.json as
// the previous checkpoint or the new one, each complete; it never sees a half file. Chosen over
// SQLite: one small file written whole once a second needs no database, and the write costs
// what tests/bench/README.md measures ("Crash recovery"). The lock is the kernel's: it is
// released when the process dies however it dies, so a restart after kill -9 takes it at once.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "sleigh/server/checkpoint.h"

namespace sleigh::server {

class StateDir {
 public:
  // Creates DIR (and its parents) if needed and locks it. Throws CheckpointError when it cannot,
  // or when another live process holds it ("... is in use by pid N").
  explicit StateDir(std::string dir);
  ~StateDir();  // unlocks
  StateDir(const StateDir&) = delete;
  StateDir& operator=(const StateDir&) = delete;

  // The checkpoint in DIR; nothing when there is none yet. Throws CheckpointError
  // "DIR/fleet.json: <field>: <why>" for a file that cannot be read or decoded.
  std::optional<FleetCheckpoint> Load() const;
  // Replaces the checkpoint with `text`, atomically (above). Throws CheckpointError on an I/O
  // failure; the previous checkpoint is then still in place.
  void Write(const std::string& text);

  const std::string& dir() const { return dir_; }
  std::string checkpoint_path() const { return dir_ + "/fleet.json"; }

 private:
  std::string dir_;
  int lock_fd_ = -1;
};

// The thread that encodes and writes checkpoints, so the simulation thread only copies plain
// data (ServerLoop::Capture) and hands it over. Offer never waits for I/O: a checkpoint not
// started yet is replaced by the newer one (counted as dropped), so a slow disk delays
// checkpoints, never ticks.
class CheckpointWriter {
 public:
  struct Stats {
    uint64_t written = 0, dropped = 0, failed = 0;
    double last_seconds = 0.0, max_seconds = 0.0;  // encode + write + fsync + rename [s wall]
    size_t last_bytes = 0;
  };
  // `on_error` is called on the writer thread with one line when a write fails.
  CheckpointWriter(StateDir& dir, std::function<void(const std::string&)> on_error);
  // Writes the checkpoint still pending (the last one, at a clean stop), then joins; Offer
  // after Stop is ignored. The destructor stops.
  void Stop();
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  void Offer(FleetCheckpoint checkpoint);  // any thread
  Stats stats() const;

 private:
  void Run();

  StateDir& dir_;
  std::function<void(const std::string&)> on_error_;
  mutable std::mutex mu_;
  std::condition_variable wake_;
  std::optional<FleetCheckpoint> pending_;
  bool stop_ = false;
  Stats stats_;
  std::thread thread_;  // last: starts after everything it uses exists
};

}  // namespace sleigh::server
