#pragma once
/// @file One child process: fork/exec with argv and environment, signals, wait with timeout,
/// output lines, and kill on destruction (what the launcher, `faults`, `bench` and the
/// recorder benchmark start their processes with).
#include <sys/types.h>

#include <string>
#include <utility>
#include <vector>

namespace hyfcq::runtime {

/// How a child is started.
struct SpawnOptions {
  /// Where the child's stdout and stderr go.
  enum class Output { kInherit, kPipe, kDevNull };
  Output output{Output::kInherit};
  /// Variables set in the child's environment (on top of the parent's).
  std::vector<std::pair<std::string, std::string>> env;
  /// The child leads a process group of its own: signal_group() reaches everything it starts.
  bool own_process_group{false};
  /// Signal the child gets when the thread that started it dies (0 = none): no orphans.
  int parent_death_signal{0};
};

/// A started child process. Movable, not copyable; the destructor SIGKILLs a child (its group
/// with own_process_group) that is still running and reaps it.
class ChildProcess {
 public:
  ChildProcess() = default;
  /// Forks and execs `argv` (argv[0] is a path). An exec failure is reported by the child on its
  /// stderr ("cannot exec PATH: reason") and as exit code 127.
  /// @throws std::runtime_error when the pipe or the fork fails, or argv is empty.
  static ChildProcess spawn(const std::vector<std::string>& argv, const SpawnOptions& options = {});

  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  /// Process id; -1 when nothing was started.
  pid_t pid() const { return pid_; }
  /// Started and not reaped yet.
  bool running() const { return pid_ > 0 && !exited_; }
  /// Reaped; status() is valid.
  bool exited() const { return exited_; }
  /// Raw wait status (WIFEXITED, WTERMSIG, ...).
  int status() const { return status_; }
  /// Exit code, or 128 + signal for a child killed by a signal.
  int exit_code() const;
  /// Read end of the output pipe (Output::kPipe, non-blocking); -1 otherwise or once closed.
  int output_fd() const { return out_fd_; }

  /// Sends `sig` to the child (no-op when nothing was started).
  void signal(int sig) const;
  /// Sends `sig` to the child's process group (own_process_group), else to the child; also
  /// after the child was reaped, to what is left of its group.
  void signal_group(int sig) const;
  /// Reaps the child if it has exited (does not block); true once it has.
  bool poll();
  /// Waits up to `timeout_s` (< 0: without limit); true if the child has exited.
  bool wait(double timeout_s = -1.0);
  /// wait(timeout_s); a child still running then is SIGKILLed (its group with
  /// own_process_group) and reaped.
  void finish(double timeout_s);

  /// Reads what the child wrote so far (non-blocking; closes the pipe at its end) and returns
  /// the complete lines; with `flush_partial` also a last line without its newline.
  std::vector<std::string> read_lines(bool flush_partial = false);
  /// Closes the read end of the output pipe.
  void close_output();

 private:
  void release();

  pid_t pid_{-1};
  int out_fd_{-1};
  bool own_group_{false};
  bool exited_{false};
  int status_{0};
  std::string partial_;
};

/// "exited with code N", "killed by signal NAME" for a wait status.
std::string describe_wait_status(int status);

}  // namespace hyfcq::runtime
