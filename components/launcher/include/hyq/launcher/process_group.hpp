#pragma once
// Starting and stopping the system's processes (the scenario runner, the
// integration tests): each child in its own process group, its output to a
// log file, stopped with SIGINT and, failing that, SIGKILL.
#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hyq::launcher {

struct ChildSpec {
  std::string name;        // for messages and the log file name
  std::string executable;  // path
  std::vector<std::string> args;
  std::map<std::string, std::string> env;  // added to the inherited environment
  std::string log_path;                    // stdout and stderr; empty: inherit
  int nice = 0;                            // scheduling niceness (-20..19); < 0 needs the privilege
  int rt_priority = 0;                     // > 0: SCHED_FIFO at this priority (1..99), needs the privilege
  std::vector<int> cpus;                   // not empty: the CPUs it may run on (sched_setaffinity)
};

struct ExitInfo {
  bool exited = false;  // false while running
  int code = -1;        // exit status, when exited normally
  int signal = 0;       // terminating signal, if any
  bool killed = false;  // we had to SIGKILL it
};

class ProcessGroup {
 public:
  ProcessGroup() = default;
  ~ProcessGroup();  // kills whatever still runs
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  // Starts a child; returns its index. Throws std::runtime_error on failure.
  std::size_t start(const ChildSpec& spec);
  // Sends a signal to one child.
  void signal(std::size_t i, int sig);
  // SIGINT, then waits up to timeout, then SIGKILL. Returns how it ended.
  ExitInfo stop(std::size_t i, std::chrono::milliseconds timeout = std::chrono::seconds(10));
  // Kills at once (SIGKILL), as a crash would.
  ExitInfo kill(std::size_t i);
  // Non-blocking check.
  bool running(std::size_t i);
  ExitInfo wait(std::size_t i, std::chrono::milliseconds timeout);
  const ExitInfo& info(std::size_t i) const { return children_[i].info; }
  const ChildSpec& spec(std::size_t i) const { return children_[i].spec; }
  pid_t pid(std::size_t i) const { return children_[i].pid; }
  std::size_t size() const { return children_.size(); }

 private:
  struct Child {
    ChildSpec spec;
    pid_t pid = -1;
    ExitInfo info;
  };
  bool reap(Child& c, bool block);
  std::vector<Child> children_;
};

// A DDS domain id no other run on this machine holds (a lock file per id
// under /tmp/hyq-domains), held until the object is destroyed.
class DomainLease {
 public:
  explicit DomainLease(int first = 100, int last = 230);
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  int domain() const { return domain_; }

 private:
  int domain_ = -1;
  int fd_ = -1;
};

// Directory of the built executables (build/bin): $HYQ_BIN_DIR, else the
// directory of the running executable.
std::string bin_dir();

}  // namespace hyq::launcher
