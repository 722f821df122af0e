#include "process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace sleigh::testing {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string MakeTempDir() {
  char templ[] = "/tmp/sleigh-e2e-XXXXXX";
  if (mkdtemp(templ) == nullptr) throw std::runtime_error("mkdtemp failed");
  return templ;
}

}  // namespace

std::string Bin(const std::string& name) { return std::string(SLEIGH_BIN_DIR) + "/" + name; }

Process::Process(std::vector<std::string> argv) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri == nullptr || uri[0] == '\0')
    throw std::runtime_error("refusing to start " + argv.at(0) + ": CYCLONEDDS_URI is not set");
  dir_ = MakeTempDir();
  const std::string out_path = dir_ + "/out", err_path = dir_ + "/err";
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  // fork + exec rather than posix_spawn, for PR_SET_PDEATHSIG: when ctest kills a test that hit
  // its TIMEOUT, the servers and clients it started die with it instead of staying on the domain.
  // Between fork and exec the child calls only async-signal-safe functions (the parent has
  // threads).
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("cannot start " + argv[0]);
  if (pid_ == 0) {
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(127);
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0 || dup2(out, 1) < 0 || dup2(err, 2) < 0) _exit(127);
    execve(args[0], args.data(), environ);
    _exit(127);
  }
}

Process::~Process() {
  if (!reaped_) {
    Signal(SIGTERM);
    if (Wait(std::chrono::seconds(3)) < 0) {
      Signal(SIGKILL);
      Wait(std::chrono::seconds(10));
    }
  }
  std::remove((dir_ + "/out").c_str());
  std::remove((dir_ + "/err").c_str());
  rmdir(dir_.c_str());
}

void Process::Signal(int sig) {
  if (!reaped_ && pid_ > 0) kill(pid_, sig);
}

int Process::Wait(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!reaped_) {
    int st = 0;
    const pid_t r = waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      break;
    }
    if (std::chrono::steady_clock::now() >= end) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status_;
}

bool Process::running() { return Wait(std::chrono::milliseconds(0)) < 0; }
std::string Process::out() const { return Slurp(dir_ + "/out"); }
std::string Process::err() const { return Slurp(dir_ + "/err"); }

RunResult Run(std::vector<std::string> argv, std::chrono::milliseconds timeout) {
  Process p(std::move(argv));
  RunResult r;
  r.status = p.Wait(timeout);
  if (r.status < 0) {
    p.Signal(SIGKILL);
    p.Wait(std::chrono::seconds(5));
    r.status = -1;
  }
  r.out = p.out();
  r.err = p.err();
  return r;
}

TempFile::TempFile(const std::string& contents) {
  char templ[] = "/tmp/sleigh-e2e-config-XXXXXX";
  const int fd = mkstemp(templ);
  if (fd < 0) throw std::runtime_error("mkstemp failed");
  close(fd);
  path_ = templ;
  std::ofstream(path_) << contents;
}

TempFile::~TempFile() { std::remove(path_.c_str()); }

}  // namespace sleigh::testing
