// Child processes for the end-to-end tests: our real programs (sleighd, sleighctl, the example
// controller), started with posix_spawn, stdout/stderr captured in files, ended by their PID
// only. Refuses to start anything when CYCLONEDDS_URI is unset: every DDS process of the tests
// must use the project's loopback-only configuration.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace sleigh::testing {

// build/bin/<name>
std::string Bin(const std::string& name);

class Process {
 public:
  // Throws std::runtime_error when CYCLONEDDS_URI is unset or the program cannot start.
  explicit Process(std::vector<std::string> argv);
  ~Process();  // SIGTERM, then SIGKILL after 3 s; always reaped
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  void Signal(int sig);
  // Exit status (128 + signal when killed), or -1 if still running after `timeout`.
  int Wait(std::chrono::milliseconds timeout);
  bool running();
  std::string out() const;  // everything written to stdout so far
  std::string err() const;

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = -1;
  std::string dir_;
};

struct RunResult {
  int status = -1;
  std::string out, err;
};
// Runs a program to its end (killed after `timeout`, status -1 then).
RunResult Run(std::vector<std::string> argv,
              std::chrono::milliseconds timeout = std::chrono::seconds(20));

// The e2e config file is written here and removed with the object.
class TempFile {
 public:
  explicit TempFile(const std::string& contents);
  ~TempFile();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace sleigh::testing
