#include "cli_util.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "hyfcq/runtime/container.hpp"
#include "hyfcq/runtime/topic_registry.hpp"

namespace hyfcq::cli {

namespace rt = hyfcq::runtime;
namespace v = hyfcq::runtime::validate;

namespace {
std::atomic<bool> g_stop{false};
std::mutex g_stop_mutex;
std::condition_variable g_stop_cv;
std::once_flag g_signals_once;
}  // namespace

void request_stop() {
  g_stop = true;
  std::lock_guard<std::mutex> lock(g_stop_mutex);
  g_stop_cv.notify_all();
}

void install_stop_signals() {
  std::call_once(g_signals_once, [] { rt::watch_termination_signals([](int) { request_stop(); }); });
}

bool stop_requested() { return g_stop.load(); }

bool sleep_unless_stopped(std::chrono::duration<double> duration) {
  if (!(duration.count() > 0)) return !g_stop.load();
  // Beyond a day the wait is split (condition_variable::wait_for overflows on huge durations).
  const auto slice = std::chrono::duration<double>(std::min(duration.count(), 86400.0));
  std::unique_lock<std::mutex> lock(g_stop_mutex);
  const bool stopped = g_stop_cv.wait_for(lock, slice, [] { return g_stop.load(); });
  if (stopped) return false;
  if (duration > slice) {
    lock.unlock();
    return sleep_unless_stopped(duration - slice);
  }
  return true;
}

CLI::Validator number_in(const v::Bounds& bounds, const std::string& unit, bool integer) {
  std::string description = "NUMBER in " + v::format_bounds(bounds) + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [bounds, unit, integer](std::string& text) -> std::string {
        const auto problem = v::problem(text, bounds, unit, integer);
        return problem ? *problem : std::string();
      },
      description);
}

CLI::Validator domain_id() { return number_in(v::limits::kDomainId, "", true); }

void refuse_to_overwrite(const std::string& path, bool force, const std::string& what) {
  std::error_code ec;
  if (!force && std::filesystem::exists(path, ec)) {
    throw std::runtime_error(what + " '" + path + "' exists; pass --force to overwrite it");
  }
}

std::vector<std::string> table_topic_names() {
  std::vector<std::string> names;
  for (const rt::TopicInfo* t : rt::all_topics()) {
    names.push_back(t->name);
    names.push_back(t->dds_name);
  }
  return names;
}

std::string topic_hint(const std::string& name) {
  if (rt::find_topic(name) != nullptr) return "";
  return v::did_you_mean(name, table_topic_names());
}

}  // namespace hyfcq::cli
