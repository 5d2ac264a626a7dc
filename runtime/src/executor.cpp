#include "hyfcq/runtime/executor.hpp"

#include <algorithm>
#include <stdexcept>

namespace hyfcq::runtime {

// ---------------------------------------------------------------- ThreadedExecutor

struct ThreadedExecutor::Worker {
  struct Timed {
    int64_t due_steady_ns;
    uint64_t order;
    int64_t period_ns;
    std::shared_ptr<CallbackGroup> group;
    std::shared_ptr<std::function<void()>> work;
    std::shared_ptr<std::atomic<bool>> alive;
    bool operator>(const Timed& o) const {
      return due_steady_ns != o.due_steady_ns ? due_steady_ns > o.due_steady_ns : order > o.order;
    }
  };

  std::mutex mutex;
  std::condition_variable cv;
  std::deque<std::pair<std::shared_ptr<CallbackGroup>, std::function<void()>>> ready;
  std::vector<Timed> timed;  // min-heap
  uint64_t next_order{0};
  bool stop{false};
  std::thread thread;

  static void run(const std::shared_ptr<CallbackGroup>& group, const std::function<void()>& work) {
    if (group->frozen()) {
      group->count_dropped();
      return;
    }
    work();
  }

  void loop() {
    std::unique_lock<std::mutex> lock(mutex);
    while (!stop) {
      if (!ready.empty()) {
        auto item = std::move(ready.front());
        ready.pop_front();
        lock.unlock();
        run(item.first, item.second);
        lock.lock();
        continue;
      }
      const int64_t now = steady_now_ns();
      if (!timed.empty() && timed.front().due_steady_ns <= now) {
        std::pop_heap(timed.begin(), timed.end(), std::greater<>());
        Timed t = std::move(timed.back());
        timed.pop_back();
        if (!t.alive || t.alive->load()) {
          if (t.period_ns > 0) {
            Timed next = t;
            next.due_steady_ns += t.period_ns;
            if (next.due_steady_ns < now) next.due_steady_ns = now + t.period_ns;  // overrun: skip
            timed.push_back(std::move(next));
            std::push_heap(timed.begin(), timed.end(), std::greater<>());
          }
          lock.unlock();
          run(t.group, *t.work);
          lock.lock();
        }
        continue;
      }
      if (timed.empty()) {
        cv.wait(lock);
      } else {
        cv.wait_for(lock, std::chrono::nanoseconds(timed.front().due_steady_ns - now));
      }
    }
  }
};

ThreadedExecutor::ThreadedExecutor(Mode mode) : mode_(mode) {}

ThreadedExecutor::~ThreadedExecutor() { shutdown(); }

void ThreadedExecutor::shutdown() {
  stop();
  std::vector<Worker*> workers;
  {
    std::lock_guard<std::mutex> lock(mutex_);  // not held while joining: callbacks may post
    for (auto& w : workers_) workers.push_back(w.get());
  }
  for (Worker* w : workers) {
    {
      std::lock_guard<std::mutex> lock(w->mutex);
      w->stop = true;
    }
    w->cv.notify_all();
    if (w->thread.joinable() && w->thread.get_id() != std::this_thread::get_id()) w->thread.join();
  }
}

void ThreadedExecutor::add_group(const std::shared_ptr<CallbackGroup>& group) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (assignment_.count(group.get())) return;
  if (mode_ == Mode::kIsolated || workers_.empty()) {
    auto worker = std::make_unique<Worker>();
    Worker* raw = worker.get();
    raw->thread = std::thread([raw] { raw->loop(); });
    workers_.push_back(std::move(worker));
  }
  assignment_[group.get()] = workers_.back().get();
}

ThreadedExecutor::Worker& ThreadedExecutor::worker_for(const CallbackGroup* group) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = assignment_.find(group);
  if (it == assignment_.end()) {
    throw std::logic_error("executor: callback group '" + group->name() + "' was not added");
  }
  return *it->second;
}

void ThreadedExecutor::post(const std::shared_ptr<CallbackGroup>& group, std::function<void()> work) {
  Worker& w = worker_for(group.get());
  {
    std::lock_guard<std::mutex> lock(w.mutex);
    w.ready.emplace_back(group, std::move(work));
  }
  w.cv.notify_one();
}

void ThreadedExecutor::post_after(const std::shared_ptr<CallbackGroup>& group, int64_t delay_ns,
                                  std::function<void()> work) {
  Worker& w = worker_for(group.get());
  {
    std::lock_guard<std::mutex> lock(w.mutex);
    w.timed.push_back({steady_now_ns() + std::max<int64_t>(0, delay_ns), w.next_order++, 0, group,
                       std::make_shared<std::function<void()>>(std::move(work)), nullptr});
    std::push_heap(w.timed.begin(), w.timed.end(), std::greater<>());
  }
  w.cv.notify_one();
}

TimerHandle ThreadedExecutor::add_timer(const std::shared_ptr<CallbackGroup>& group,
                                        int64_t period_ns, std::function<void()> callback) {
  if (period_ns <= 0) throw std::invalid_argument("timer period must be > 0");
  Worker& w = worker_for(group.get());
  auto alive = std::make_shared<std::atomic<bool>>(true);
  {
    std::lock_guard<std::mutex> lock(w.mutex);
    w.timed.push_back({steady_now_ns() + period_ns, w.next_order++, period_ns, group,
                       std::make_shared<std::function<void()>>(std::move(callback)), alive});
    std::push_heap(w.timed.begin(), w.timed.end(), std::greater<>());
  }
  w.cv.notify_one();
  return TimerHandle(alive);
}

void ThreadedExecutor::spin() {
  std::unique_lock<std::mutex> lock(stop_mutex_);
  stop_cv_.wait(lock, [this] { return stopping_.load(); });
}

void ThreadedExecutor::stop() {
  {
    std::lock_guard<std::mutex> lock(stop_mutex_);
    stopping_.store(true);
  }
  stop_cv_.notify_all();
}

// ---------------------------------------------------------------- LockstepExecutor

LockstepExecutor::LockstepExecutor(double real_time_factor) : real_time_factor_(real_time_factor) {}

void LockstepExecutor::add_group(const std::shared_ptr<CallbackGroup>&) {}

void LockstepExecutor::post(const std::shared_ptr<CallbackGroup>& group, std::function<void()> work) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    posted_.emplace_back(group, std::move(work));
  }
  cv_.notify_one();
}

void LockstepExecutor::post_after(const std::shared_ptr<CallbackGroup>& group, int64_t delay_ns,
                                  std::function<void()> work) {
  std::lock_guard<std::mutex> lock(mutex_);
  timed_.push_back({clock_.now_ns() + std::max<int64_t>(0, delay_ns), next_order_++, 0, group,
                    std::make_shared<std::function<void()>>(std::move(work)), nullptr});
  std::push_heap(timed_.begin(), timed_.end(), Later());
}

TimerHandle LockstepExecutor::add_timer(const std::shared_ptr<CallbackGroup>& group,
                                        int64_t period_ns, std::function<void()> callback) {
  if (period_ns <= 0) throw std::invalid_argument("timer period must be > 0");
  auto alive = std::make_shared<std::atomic<bool>>(true);
  std::lock_guard<std::mutex> lock(mutex_);
  timed_.push_back({clock_.now_ns() + period_ns, next_order_++, period_ns, group,
                    std::make_shared<std::function<void()>>(std::move(callback)), alive});
  std::push_heap(timed_.begin(), timed_.end(), Later());
  return TimerHandle(alive);
}

void LockstepExecutor::run_item(const std::shared_ptr<CallbackGroup>& group,
                                const std::function<void()>& work) {
  if (group && group->frozen()) {
    group->count_dropped();
    return;
  }
  ++executed_;
  work();
}

bool LockstepExecutor::drain_posted() {
  bool any = false;
  for (;;) {
    std::pair<std::shared_ptr<CallbackGroup>, std::function<void()>> item;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (posted_.empty()) return any;
      item = std::move(posted_.front());
      posted_.pop_front();
    }
    any = true;
    run_item(item.first, item.second);
  }
}

void LockstepExecutor::run_ready() {
  for (;;) {
    drain_posted();
    TimedItem item;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (timed_.empty() || timed_.front().due_ns > clock_.now_ns()) {
        if (posted_.empty()) return;
        continue;
      }
      std::pop_heap(timed_.begin(), timed_.end(), Later());
      item = std::move(timed_.back());
      timed_.pop_back();
      if (item.alive && !item.alive->load()) continue;
      if (item.period_ns > 0) {
        TimedItem next = item;
        next.due_ns += item.period_ns;  // keeps its creation order for ties
        timed_.push_back(std::move(next));
        std::push_heap(timed_.begin(), timed_.end(), Later());
      }
    }
    run_item(item.group, *item.work);
  }
}

bool LockstepExecutor::run_until(int64_t t_ns) {
  const int64_t wall_start = steady_now_ns();
  const int64_t sim_start = clock_.now_ns();
  while (!stopping_.load()) {
    run_ready();
    if (stopping_.load()) break;
    int64_t next_due;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      next_due = timed_.empty() ? t_ns : std::min(t_ns, timed_.front().due_ns);
    }
    if (next_due <= clock_.now_ns() && clock_.now_ns() >= t_ns) return true;
    if (real_time_factor_ > 0.0) {
      const int64_t wall_target =
          wall_start + static_cast<int64_t>((next_due - sim_start) / real_time_factor_);
      std::unique_lock<std::mutex> lock(mutex_);
      while (!stopping_.load() && posted_.empty() && steady_now_ns() < wall_target) {
        cv_.wait_for(lock, std::chrono::nanoseconds(wall_target - steady_now_ns()));
      }
      if (!posted_.empty()) continue;  // external input: run it at the current sim time
    }
    clock_.set_ns(std::max(clock_.now_ns(), next_due));
  }
  return false;
}

void LockstepExecutor::spin() {
  while (!stopping_.load()) {
    if (!run_until(clock_.now_ns() + kNsPerS)) break;
  }
}

void LockstepExecutor::stop() {
  stopping_.store(true);
  cv_.notify_all();
}

}  // namespace hyfcq::runtime
