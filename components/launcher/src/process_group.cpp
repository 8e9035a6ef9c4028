#include "hyq/launcher/process_group.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace hyq::launcher {

ProcessGroup::~ProcessGroup() {
  for (std::size_t i = 0; i < children_.size(); ++i)
    if (children_[i].pid > 0 && !children_[i].info.exited) kill(i);
}

std::size_t ProcessGroup::start(const ChildSpec& spec) {
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    const std::string s(*e);
    const auto eq = s.find('=');
    if (eq != std::string::npos && spec.env.count(s.substr(0, eq))) continue;
    env_strings.push_back(s);
  }
  for (const auto& [k, v] : spec.env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);

  std::vector<std::string> argv_strings{spec.executable};
  argv_strings.insert(argv_strings.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  for (auto& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  // fork + exec rather than posix_spawn: the child asks to be killed when
  // its parent dies (PR_SET_PDEATHSIG), so a crashed runner or test never
  // leaves a robot stack running on its own.
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(spec.executable + ": cannot start: " + std::strerror(errno));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the parent is already gone
    setpgid(0, 0);  // own process group: a Ctrl-C reaches the runner, which stops the children in order
    sigset_t empty;
    sigemptyset(&empty);
    sigprocmask(SIG_SETMASK, &empty, nullptr);
    const int in = open("/dev/null", O_RDONLY);
    if (in >= 0) dup2(in, STDIN_FILENO);
    if (!spec.log_path.empty()) {
      const int out = open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (out >= 0) {
        dup2(out, STDOUT_FILENO);
        dup2(out, STDERR_FILENO);
      }
    }
    // best effort: without the privilege the process runs at the default
    // (said in its log). SCHED_FIFO is inherited by every thread the
    // process starts, DDS's receive threads included; the kernel's RT
    // throttling (sched_rt_runtime_us) still leaves the rest of the machine
    // its share.
    if (spec.nice != 0) (void)setpriority(PRIO_PROCESS, 0, spec.nice);
    if (!spec.cpus.empty()) {
      cpu_set_t set;
      CPU_ZERO(&set);
      for (const int c : spec.cpus) CPU_SET(c, &set);
      if (sched_setaffinity(0, sizeof(set), &set) != 0)
        dprintf(STDERR_FILENO, "launcher: CPU affinity not set (%s); running on every CPU\n", std::strerror(errno));
    }
    if (spec.rt_priority > 0) {
      sched_param sp{};
      sp.sched_priority = spec.rt_priority;
      if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
        dprintf(STDERR_FILENO, "launcher: SCHED_FIFO priority %d not granted (%s); running at the default policy\n",
                spec.rt_priority, std::strerror(errno));
    }
    execve(spec.executable.c_str(), argv.data(), envp.data());
    _exit(127);
  }
  children_.push_back({spec, pid, {}});
  return children_.size() - 1;
}

bool ProcessGroup::reap(Child& c, bool block) {
  if (c.info.exited) return true;
  int status = 0;
  const pid_t r = waitpid(c.pid, &status, block ? 0 : WNOHANG);
  if (r != c.pid) return false;
  c.info.exited = true;
  if (WIFEXITED(status)) c.info.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) c.info.signal = WTERMSIG(status);
  return true;
}

void ProcessGroup::signal(std::size_t i, int sig) {
  Child& c = children_[i];
  if (!c.info.exited) ::kill(c.pid, sig);
}

bool ProcessGroup::running(std::size_t i) { return !reap(children_[i], false); }

ExitInfo ProcessGroup::wait(std::size_t i, std::chrono::milliseconds timeout) {
  Child& c = children_[i];
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!reap(c, false) && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return c.info;
}

ExitInfo ProcessGroup::stop(std::size_t i, std::chrono::milliseconds timeout) {
  Child& c = children_[i];
  if (c.info.exited) return c.info;
  ::kill(c.pid, SIGINT);
  wait(i, timeout);
  if (!c.info.exited) {
    ::kill(c.pid, SIGKILL);
    reap(c, true);
    c.info.killed = true;
  }
  return c.info;
}

ExitInfo ProcessGroup::kill(std::size_t i) {
  Child& c = children_[i];
  if (c.info.exited) return c.info;
  ::kill(c.pid, SIGKILL);
  reap(c, true);
  c.info.killed = true;
  return c.info;
}

DomainLease::DomainLease(int first, int last) {
  const std::string dir = "/tmp/hyq-domains";
  ::mkdir(dir.c_str(), 0777);
  std::vector<int> ids;
  for (int d = first; d <= last; ++d) ids.push_back(d);
  std::mt19937 rng(std::random_device{}());
  std::shuffle(ids.begin(), ids.end(), rng);
  for (int d : ids) {
    const std::string path = dir + "/" + std::to_string(d) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      domain_ = d;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw std::runtime_error("no free DDS domain id in " + std::to_string(first) + ".." + std::to_string(last));
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

std::string bin_dir() {
  if (const char* d = std::getenv("HYQ_BIN_DIR")) return d;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return ".";
  return exe.parent_path().string();
}

}  // namespace hyq::launcher
