#include "child_processes.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace nadc::cli {

std::string executableDirectory() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

ChildProcesses::~ChildProcesses() {
  std::vector<std::string> killed;
  stopEvery(5.0, killed);
}

void ChildProcesses::start(const ChildSpec& spec) {
  std::vector<std::string> argv_storage{spec.executable};
  argv_storage.insert(argv_storage.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot fork for " + spec.name + ": " + strerror(errno));
  if (pid == 0) {
    // Child: die with nadc up, whatever way it ends; default signal dispositions and mask.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    setpgid(0, 0);  // a terminal's Ctrl-C reaches nadc up only; it stops the children
    if (!spec.log_file.empty()) {
      const int fd = open(spec.log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
      }
    }
    // Nothing of nadc up's own but the standard streams: Fast DDS 2.9.1 opens its sockets
    // without close-on-exec, and every service held the recorder's sockets open.
    close_range(3, ~0U, 0);
    execv(spec.executable.c_str(), argv.data());
    _exit(127);
  }
  children_.push_back(Child{spec, pid, true, 0});
}

std::string ChildProcesses::describe(const Child& c) {
  const std::string who = c.spec.name + " (pid " + std::to_string(c.pid) + ")";
  if (WIFEXITED(c.status)) {
    const int code = WEXITSTATUS(c.status);
    std::string s = who + " exited with code " + std::to_string(code);
    if (code == 127) s += " (could not run " + c.spec.executable + ")";
    if (code == 2) s += " (bad configuration)";
    return s;
  }
  if (WIFSIGNALED(c.status)) {
    const int sig = WTERMSIG(c.status);
    std::string s =
        who + " was killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
    if (c.killed) s += " because it did not stop on SIGTERM";
    if (!c.spec.log_file.empty()) s += "; see " + c.spec.log_file;
    return s;
  }
  return who + " ended";
}

std::optional<std::string> ChildProcesses::reapEnded() {
  for (Child& c : children_) {
    if (!c.running) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.running = false;
      c.status = status;
      std::string why = describe(c);
      if (!c.spec.log_file.empty() && !WIFSIGNALED(status)) why += "; see " + c.spec.log_file;
      ended_.push_back(why);
      return why;
    }
  }
  return std::nullopt;
}

std::vector<std::string> ChildProcesses::stopAll(double grace_s) {
  std::vector<std::string> killed;
  std::vector<std::string> bad = stopEvery(grace_s, killed);
  if (killed.empty()) return bad;
  std::string why = "services did not stop within " + std::to_string(grace_s).substr(0, 4) +
                    " s of SIGTERM and were SIGKILLed: ";
  for (std::size_t i = 0; i < killed.size(); ++i) why += (i ? ", " : "") + killed[i];
  for (const std::string& e : ended_) why += "; before that: " + e;
  ended_.clear();
  throw std::runtime_error(why);
}

std::vector<std::string> ChildProcesses::stopEvery(double grace_s,
                                                   std::vector<std::string>& killed) {
  for (Child& c : children_) {
    if (c.running) kill(c.pid, SIGTERM);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  bool any_running = true;
  while (any_running) {
    any_running = false;
    for (Child& c : children_) {
      if (!c.running) continue;
      int status = 0;
      if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
        c.running = false;
        c.status = status;
      } else {
        any_running = true;
      }
    }
    if (!any_running) break;
    if (std::chrono::steady_clock::now() > deadline) {
      for (Child& c : children_) {
        if (!c.running) continue;
        kill(c.pid, SIGKILL);
        waitpid(c.pid, &c.status, 0);
        c.running = false;
        c.killed = true;
      }
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::vector<std::string> bad;
  for (const Child& c : children_) {
    if (!(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0)) bad.push_back(describe(c));
    if (c.killed) killed.push_back(c.spec.name + " (pid " + std::to_string(c.pid) + ")");
  }
  children_.clear();
  return bad;
}

}  // namespace nadc::cli
