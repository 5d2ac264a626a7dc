#pragma once
/// @file Test helper: a child process with its combined stdout/stderr captured.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace hyfcq::testing {

/// Path of an executable in the build's bin/ (HYFCQ_BINARY_DIR is set by CTest).
inline std::string bin(const std::string& name) {
  const char* dir = std::getenv("HYFCQ_BINARY_DIR");
  return (std::filesystem::path(dir ? dir : ".") / "bin" / name).string();
}

/// Changes into the source tree (HYFCQ_SOURCE_DIR, set by CTest), where config/ and deploy/
/// paths are relative to; false if it is not set or chdir fails.
inline bool enter_source_dir() {
  const char* dir = std::getenv("HYFCQ_SOURCE_DIR");
  return dir != nullptr && chdir(dir) == 0;
}

/// A fresh directory (mkdtemp) for this test process, named TAG_XXXXXX under the temp dir.
inline std::filesystem::path make_unique_temp_dir(const std::string& tag) {
  std::string tmpl = (std::filesystem::temp_directory_path() / (tag + "_XXXXXX")).string();
  if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + tmpl);
  return std::filesystem::path(tmpl);
}

/// Writes `text` to <dir>/<name> and returns its path.
inline std::string write_file_in(const std::filesystem::path& dir, const std::string& name,
                                 const std::string& text) {
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

/// Writes `text` to <temp>/<tag>_<pid>/<name> (directories created) and returns its path.
inline std::string write_temp_file(const std::string& tag, const std::string& name,
                                   const std::string& text) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (tag + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return write_file_in(dir, name, text);
}

/// Forks and execs `args`; SIGKILLs the process on destruction if it is still running.
struct Child {
  pid_t pid{-1};
  int fd{-1};
  std::string output;
  bool output_closed{false};  ///< the child closed its end of the pipe (read returned 0)

  explicit Child(const std::vector<std::string>& args) {
    // Everything the child needs is prepared before fork(): the test process runs DDS
    // threads, so the child may only make async-signal-safe calls until execv.
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    int fds[2];
    if (pipe(fds) != 0) return;
    pid = fork();
    if (pid == 0) {
      dup2(fds[1], 1);
      dup2(fds[1], 2);
      close(fds[0]);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(fds[1]);
    fd = fds[0];
    fcntl(fd, F_SETFL, O_NONBLOCK);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
    if (fd >= 0) close(fd);
  }
  /// Reads what the child printed, waiting up to `timeout_ms` for something. After the end of
  /// the output (the child closed it, e.g. while exiting) it just waits: poll() would return at
  /// once and turn the callers' loops into a spin.
  void pump(int timeout_ms = 10) {
    if (output_closed) {
      std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
      return;
    }
    pollfd p{fd, POLLIN, 0};
    poll(&p, 1, timeout_ms);
    char buf[4096];
    ssize_t n;
    while ((n = read(fd, buf, sizeof(buf))) > 0) output.append(buf, static_cast<size_t>(n));
    if (n == 0) output_closed = true;
  }
  /// Waits for the exit; returns the exit code (128 + signal if killed) or -1 on timeout.
  /// The timeout is wall-clock time.
  int wait_exit(int timeout_ms) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    do {
      pump(10);
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) == pid) {
        pump(0);
        pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
    } while (std::chrono::steady_clock::now() < deadline);
    return -1;
  }
  /// Sends a signal to the child.
  void signal(int sig) const {
    if (pid > 0) kill(pid, sig);
  }
  /// Waits until the output contains `needle`.
  bool wait_output(const std::string& needle, int timeout_ms) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    do {
      pump(10);
      if (output.find(needle) != std::string::npos) return true;
    } while (std::chrono::steady_clock::now() < deadline);
    return false;
  }
};

}  // namespace hyfcq::testing
