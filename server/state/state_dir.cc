#include "sleigh/server/state_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "sleigh/server/checkpoint_json.h"

namespace sleigh::server {
namespace {

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

// write() until all of `text` is out (it may write less than asked).
bool WriteAll(int fd, const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

StateDir::StateDir(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw CheckpointError("state_dir " + dir_ + ": cannot be created: " + ec.message());
  const std::string lock = dir_ + "/lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw CheckpointError(Errno("state_dir " + lock));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    std::ifstream in(lock);
    std::string pid;
    std::getline(in, pid);
    ::close(lock_fd_);
    throw CheckpointError("state_dir " + dir_ + ": is in use by another sleighd" +
                          (pid.empty() ? "" : " (pid " + pid + ")"));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(lock_fd_, 0) != 0 || !WriteAll(lock_fd_, pid)) {
    ::close(lock_fd_);
    throw CheckpointError(Errno("state_dir " + lock));
  }
  std::filesystem::remove(checkpoint_path() + ".tmp", ec);  // a write cut short by a crash
}

StateDir::~StateDir() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

std::optional<FleetCheckpoint> StateDir::Load() const {
  const std::string path = checkpoint_path();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (!std::filesystem::exists(path)) return std::nullopt;
    throw CheckpointError(path + ": cannot be read");
  }
  std::stringstream text;
  text << in.rdbuf();
  try {
    return DecodeCheckpoint(text.str());
  } catch (const CheckpointError& e) {
    throw CheckpointError(path + ": " + e.what());
  }
}

void StateDir::Write(const std::string& text) {
  const std::string path = checkpoint_path();
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw CheckpointError(Errno(tmp));
  const bool ok = WriteAll(fd, text) && ::fsync(fd) == 0;
  const std::string failure = ok ? "" : Errno(tmp);
  ::close(fd);
  if (!ok) throw CheckpointError(failure);
  if (::rename(tmp.c_str(), path.c_str()) != 0) throw CheckpointError(Errno("rename to " + path));
  const int dir_fd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd < 0) throw CheckpointError(Errno(dir_));
  const bool synced = ::fsync(dir_fd) == 0;
  ::close(dir_fd);
  if (!synced) throw CheckpointError(Errno("fsync " + dir_));
}

CheckpointWriter::CheckpointWriter(StateDir& dir, std::function<void(const std::string&)> on_error)
    : dir_(dir), on_error_(std::move(on_error)), thread_([this] { Run(); }) {}

void CheckpointWriter::Stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

CheckpointWriter::~CheckpointWriter() { Stop(); }

void CheckpointWriter::Offer(FleetCheckpoint checkpoint) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stop_) return;
    if (pending_) ++stats_.dropped;
    pending_ = std::move(checkpoint);
  }
  wake_.notify_one();
}

CheckpointWriter::Stats CheckpointWriter::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stats_;
}

void CheckpointWriter::Run() {
  for (;;) {
    std::optional<FleetCheckpoint> next;
    {
      std::unique_lock<std::mutex> lock(mu_);
      wake_.wait(lock, [this] { return stop_ || pending_; });
      if (!pending_) return;  // stopped, nothing left to write
      next.swap(pending_);
    }
    const auto start = std::chrono::steady_clock::now();
    std::string error;
    size_t bytes = 0;
    try {
      const std::string text = EncodeCheckpoint(*next);
      bytes = text.size();
      dir_.Write(text);
    } catch (const std::exception& e) {
      error = e.what();
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (error.empty()) {
        ++stats_.written;
        stats_.last_seconds = seconds;
        stats_.max_seconds = std::max(stats_.max_seconds, seconds);
        stats_.last_bytes = bytes;
      } else {
        ++stats_.failed;
      }
    }
    if (!error.empty() && on_error_)
      on_error_("checkpoint not written (the previous one stays): " + error);
  }
}

}  // namespace sleigh::server
