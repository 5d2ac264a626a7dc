#pragma once
/// @file Executors: who runs component callbacks, and when.
///
/// Every component owns one CallbackGroup. Callbacks of one group never run concurrently, so
/// component code needs no locks. Three executors:
///  - ThreadedExecutor(kIsolated): one worker thread per group (default for containers);
///  - ThreadedExecutor(kSingle): one worker thread for all groups (ROS 2's default container);
///  - LockstepExecutor: one thread, simulated time; timers fire in (due time, creation order)
///    and posted work runs FIFO, so a run is reproducible and goes as fast as the CPU allows.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hyfcq/runtime/clock.hpp"

namespace hyfcq::runtime {

class Executor;

/// Serial queue of one component. Work posted to a frozen group is dropped (fault hook).
class CallbackGroup {
 public:
  explicit CallbackGroup(std::string name) : name_(std::move(name)) {}
  const std::string& name() const { return name_; }
  /// Fault hook: while frozen, callbacks of this group are dropped (counted).
  void set_frozen(bool frozen) { frozen_.store(frozen); }
  bool frozen() const { return frozen_.load(); }
  uint64_t dropped_while_frozen() const { return dropped_while_frozen_.load(); }
  void count_dropped() { dropped_while_frozen_.fetch_add(1); }

 private:
  std::string name_;
  std::atomic<bool> frozen_{false};
  std::atomic<uint64_t> dropped_while_frozen_{0};
};

/// Handle of a periodic timer; cancel() or destruction stops it.
class TimerHandle {
 public:
  TimerHandle() = default;
  TimerHandle(std::shared_ptr<std::atomic<bool>> alive) : alive_(std::move(alive)) {}
  TimerHandle(TimerHandle&&) = default;
  TimerHandle& operator=(TimerHandle&& other) {
    cancel();
    alive_ = std::move(other.alive_);
    return *this;
  }
  ~TimerHandle() { cancel(); }
  void cancel() {
    if (alive_) alive_->store(false);
    alive_.reset();
  }

 private:
  std::shared_ptr<std::atomic<bool>> alive_;
};

/// Runs the callbacks of its groups.
class Executor {
 public:
  virtual ~Executor() = default;
  /// Registers a group; call before posting to it.
  virtual void add_group(const std::shared_ptr<CallbackGroup>& group) = 0;
  /// Runs `work` on `group` as soon as possible (thread-safe).
  virtual void post(const std::shared_ptr<CallbackGroup>& group, std::function<void()> work) = 0;
  /// Runs `work` on `group` after `delay_ns` of this executor's clock (thread-safe).
  virtual void post_after(const std::shared_ptr<CallbackGroup>& group, int64_t delay_ns,
                          std::function<void()> work) = 0;
  /// Periodic timer on `group`; first call one period from now.
  virtual TimerHandle add_timer(const std::shared_ptr<CallbackGroup>& group, int64_t period_ns,
                                std::function<void()> callback) = 0;
  /// Blocks running callbacks until stop().
  virtual void spin() = 0;
  /// Makes spin() return (thread-safe, async-signal-unsafe).
  virtual void stop() = 0;
  /// stop(), then waits until no callback runs any more; later posts are dropped. The clock
  /// stays usable (components may read it while they are destroyed).
  virtual void shutdown() { stop(); }
  virtual const Clock& clock() const = 0;
};

/// Worker-thread executor on wall time.
class ThreadedExecutor final : public Executor {
 public:
  enum class Mode { kIsolated, kSingle };
  explicit ThreadedExecutor(Mode mode);
  ~ThreadedExecutor() override;

  void add_group(const std::shared_ptr<CallbackGroup>& group) override;
  void post(const std::shared_ptr<CallbackGroup>& group, std::function<void()> work) override;
  void post_after(const std::shared_ptr<CallbackGroup>& group, int64_t delay_ns,
                  std::function<void()> work) override;
  TimerHandle add_timer(const std::shared_ptr<CallbackGroup>& group, int64_t period_ns,
                        std::function<void()> callback) override;
  void spin() override;
  void stop() override;
  /// Joins every worker thread.
  void shutdown() override;
  const Clock& clock() const override { return clock_; }

 private:
  struct Worker;
  Worker& worker_for(const CallbackGroup* group);

  Mode mode_;
  WallClock clock_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::map<const CallbackGroup*, Worker*> assignment_;
  std::atomic<bool> stopping_{false};
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
};

/// Single-threaded executor on simulated time (reproducible composed simulation).
class LockstepExecutor final : public Executor {
 public:
  /// @param real_time_factor 0 = as fast as possible; 1 = paced to wall time; 2 = twice as fast.
  explicit LockstepExecutor(double real_time_factor = 0.0);

  void add_group(const std::shared_ptr<CallbackGroup>& group) override;
  void post(const std::shared_ptr<CallbackGroup>& group, std::function<void()> work) override;
  void post_after(const std::shared_ptr<CallbackGroup>& group, int64_t delay_ns,
                  std::function<void()> work) override;
  TimerHandle add_timer(const std::shared_ptr<CallbackGroup>& group, int64_t period_ns,
                        std::function<void()> callback) override;
  void spin() override;
  void stop() override;
  const Clock& clock() const override { return clock_; }

  /// Runs until simulated time reaches `t_ns` (or stop()); returns false if stopped.
  bool run_until(int64_t t_ns);
  /// Runs every callback that is ready at the current time without advancing it.
  void run_ready();
  int64_t now_ns() const { return clock_.now_ns(); }
  /// Wakes a blocked spin() when external (DDS) input arrives while paced.
  uint64_t executed_callbacks() const { return executed_; }

 private:
  struct TimedItem {
    int64_t due_ns;
    uint64_t order;  // creation order: ties resolve deterministically
    int64_t period_ns;  // 0 = one shot
    std::shared_ptr<CallbackGroup> group;
    std::shared_ptr<std::function<void()>> work;
    std::shared_ptr<std::atomic<bool>> alive;
  };
  struct Later {
    bool operator()(const TimedItem& a, const TimedItem& b) const {
      return a.due_ns != b.due_ns ? a.due_ns > b.due_ns : a.order > b.order;
    }
  };
  void run_item(const std::shared_ptr<CallbackGroup>& group, const std::function<void()>& work);
  bool drain_posted();

  SimClock clock_;
  double real_time_factor_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::pair<std::shared_ptr<CallbackGroup>, std::function<void()>>> posted_;
  std::vector<TimedItem> timed_;  // heap by Later
  uint64_t next_order_{0};
  std::atomic<bool> stopping_{false};
  uint64_t executed_{0};
};

}  // namespace hyfcq::runtime
