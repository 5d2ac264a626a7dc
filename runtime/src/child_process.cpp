#include "hyfcq/runtime/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace hyfcq::runtime {

ChildProcess ChildProcess::spawn(const std::vector<std::string>& args, const SpawnOptions& options) {
  if (args.empty()) throw std::runtime_error("spawn: empty command line");
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int fds[2] = {-1, -1};
  if (options.output == SpawnOptions::Output::kPipe && pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("pipe: ") + strerror(errno));
  }
  const int devnull =
      options.output == SpawnOptions::Output::kDevNull ? open("/dev/null", O_WRONLY | O_CLOEXEC) : -1;
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    const int err = errno;
    for (int fd : {fds[0], fds[1], devnull}) {
      if (fd >= 0) close(fd);
    }
    throw std::runtime_error(std::string("fork: ") + strerror(err));
  }
  if (pid == 0) {
    if (options.own_process_group) setpgid(0, 0);
    if (options.parent_death_signal != 0) {
      prctl(PR_SET_PDEATHSIG, options.parent_death_signal);
      if (getppid() != parent) _exit(127);  // the parent died before prctl
    }
    const int out = fds[1] >= 0 ? fds[1] : devnull;
    if (out >= 0) {
      dup2(out, STDOUT_FILENO);
      dup2(out, STDERR_FILENO);
    }
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    for (const auto& [name, value] : options.env) setenv(name.c_str(), value.c_str(), 1);
    execv(argv[0], argv.data());
    dprintf(STDERR_FILENO, "cannot exec %s: %s\n", argv[0], strerror(errno));
    _exit(127);
  }
  if (options.own_process_group) setpgid(pid, pid);  // also in the parent: no race with kill(-pid)
  if (devnull >= 0) close(devnull);
  ChildProcess child;
  child.pid_ = pid;
  child.own_group_ = options.own_process_group;
  if (fds[0] >= 0) {
    close(fds[1]);
    child.out_fd_ = fds[0];
    fcntl(child.out_fd_, F_SETFL, O_NONBLOCK);
  }
  return child;
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept { *this = std::move(other); }

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    release();
    pid_ = std::exchange(other.pid_, -1);
    out_fd_ = std::exchange(other.out_fd_, -1);
    own_group_ = other.own_group_;
    exited_ = std::exchange(other.exited_, false);
    status_ = other.status_;
    partial_ = std::move(other.partial_);
  }
  return *this;
}

ChildProcess::~ChildProcess() { release(); }

void ChildProcess::release() {
  if (running()) finish(0.0);
  close_output();
  pid_ = -1;
  exited_ = false;
}

int ChildProcess::exit_code() const {
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
  return -1;
}

void ChildProcess::signal(int sig) const {
  if (pid_ > 0) kill(pid_, sig);
}

void ChildProcess::signal_group(int sig) const {
  if (pid_ > 0) kill(own_group_ ? -pid_ : pid_, sig);
}

bool ChildProcess::poll() {
  if (exited_ || pid_ <= 0) return exited_;
  if (waitpid(pid_, &status_, WNOHANG) == pid_) exited_ = true;
  return exited_;
}

bool ChildProcess::wait(double timeout_s) {
  if (pid_ <= 0) return false;
  if (timeout_s < 0) {
    if (!exited_ && waitpid(pid_, &status_, 0) == pid_) exited_ = true;
    return exited_;
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!poll() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return exited_;
}

void ChildProcess::finish(double timeout_s) {
  if (pid_ <= 0 || wait(timeout_s)) return;
  signal_group(SIGKILL);
  wait();
}

std::vector<std::string> ChildProcess::read_lines(bool flush_partial) {
  std::vector<std::string> lines;
  if (out_fd_ >= 0) {
    char buf[8192];
    for (;;) {
      const ssize_t n = read(out_fd_, buf, sizeof buf);
      if (n > 0) {
        partial_.append(buf, static_cast<size_t>(n));
        continue;
      }
      if (n == 0) close_output();
      break;
    }
  }
  size_t pos;
  while ((pos = partial_.find('\n')) != std::string::npos) {
    lines.push_back(partial_.substr(0, pos));
    partial_.erase(0, pos + 1);
  }
  if (flush_partial && !partial_.empty()) {
    lines.push_back(partial_);
    partial_.clear();
  }
  return lines;
}

void ChildProcess::close_output() {
  if (out_fd_ >= 0) close(out_fd_);
  out_fd_ = -1;
}

std::string describe_wait_status(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "ended";
}

}  // namespace hyfcq::runtime
