#pragma once
// The service processes `nadc up` starts: fork/exec of sibling executables, each dying with
// its parent (PR_SET_PDEATHSIG), stopped with SIGTERM (then SIGKILL) on every exit path.
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace nadc::cli {

struct ChildSpec {
  std::string name;               ///< e.g. "nadc-plant[1]"
  std::string executable;         ///< path
  std::vector<std::string> args;  ///< without argv[0]
  std::string log_file;           ///< stdout+stderr go here (empty: inherit)
};

class ChildProcesses {
 public:
  ChildProcesses() = default;
  ~ChildProcesses();  ///< stops every child still running
  ChildProcesses(const ChildProcesses&) = delete;
  ChildProcesses& operator=(const ChildProcesses&) = delete;

  /// Starts a child; throws std::runtime_error if it cannot be started.
  void start(const ChildSpec& spec);
  /// The first child that has ended since the last call, as "NAME (pid P) exited with code C"
  /// or "... was killed by signal S (NAME)"; nothing if all still run.
  std::optional<std::string> reapEnded();
  /// SIGTERM to every running child, wait up to `grace_s`, then SIGKILL. Returns the names of
  /// children that did not exit with code 0 (with the reason). Throws std::runtime_error
  /// naming each child that had to be SIGKILLed (a service that does not stop on SIGTERM is
  /// a defect: its log ends mid-way, its clean-stop work, e.g. a checkpoint, is lost), with
  /// the children reapEnded() reported before.
  std::vector<std::string> stopAll(double grace_s = 5.0);

 private:
  struct Child {
    ChildSpec spec;
    pid_t pid{-1};
    bool running{true};
    int status{0};
    bool killed{false};  ///< SIGKILLed by stopAll after the grace period
  };
  /// stopAll without the throw: the names of the SIGKILLed children go to `killed`.
  std::vector<std::string> stopEvery(double grace_s, std::vector<std::string>& killed);
  static std::string describe(const Child& child);
  std::vector<Child> children_;
  std::vector<std::string> ended_;  ///< what reapEnded() reported
};

/// The directory of the running executable (to find the service binaries next to it).
std::string executableDirectory();

}  // namespace nadc::cli
