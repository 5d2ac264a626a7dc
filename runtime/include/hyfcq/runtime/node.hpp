#pragma once
/// @file The handle a component gets in its constructor: pub/sub, timers, parameters,
/// logger, clock. A component declares everything in its constructor and keeps the returned
/// handles as members (RAII: destroying them unsubscribes / stops the timer).
#include <functional>
#include <memory>
#include <string>

#include "hyfcq/runtime/executor.hpp"
#include "hyfcq/runtime/fault.hpp"
#include "hyfcq/runtime/logging.hpp"
#include "hyfcq/runtime/params.hpp"
#include "hyfcq/runtime/participant.hpp"
#include "hyfcq/runtime/pubsub.hpp"
#include "hyfcq/runtime/topic_registry.hpp"

namespace hyfcq::runtime {

/// What the container (or standalone main) gives a node.
struct NodeContext {
  std::string name;
  Participant* participant{nullptr};
  Executor* executor{nullptr};
  std::shared_ptr<CallbackGroup> group;
  Logger logger;
  std::unique_ptr<Parameters> params;
  const FaultPlan* faults{nullptr};
  /// Asks the hosting process to stop (e.g. mission finished); may be empty.
  std::function<void(const std::string& reason, int exit_code)> request_shutdown;
};

class Node {
 public:
  explicit Node(NodeContext context);
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const { return ctx_.name; }
  spdlog::logger& logger() { return *ctx_.logger; }
  Parameters& params() { return *ctx_.params; }
  const Clock& clock() const { return ctx_.executor->clock(); }
  int64_t now_ns() const { return ctx_.executor->clock().now_ns(); }
  bool simulated_time() const { return clock().is_simulated(); }

  template <typename M, typename P>
  Publisher<M> create_publisher(const Topic<M, P>& topic) {
    return Publisher<M>(std::make_unique<detail::WriterCore>(
        *ctx_.participant, *topic.info, eprosima::fastdds::dds::TypeSupport(new P())));
  }

  template <typename M, typename P>
  SubscriptionPtr<M> create_subscription(const Topic<M, P>& topic,
                                         typename Subscription<M>::Callback callback,
                                         SubscriptionOptions options = {}) {
    SubscriptionContext sc{ctx_.participant, ctx_.executor, ctx_.group,
                           ctx_.faults ? ctx_.faults->find(topic.info->name, topic.info->dds_name,
                                                           ctx_.name)
                                       : nullptr,
                           ctx_.name};
    return std::make_unique<Subscription<M>>(sc, *topic.info,
                                             eprosima::fastdds::dds::TypeSupport(new P()),
                                             std::move(callback), std::move(options));
  }

  /// Periodic timer on this component's callback group.
  TimerHandle create_timer(int64_t period_ns, std::function<void()> callback) {
    return ctx_.executor->add_timer(ctx_.group, period_ns, std::move(callback));
  }
  /// Runs `work` later on this component's group.
  void post(std::function<void()> work) { ctx_.executor->post(ctx_.group, std::move(work)); }
  void post_after(int64_t delay_ns, std::function<void()> work) {
    ctx_.executor->post_after(ctx_.group, delay_ns, std::move(work));
  }
  /// Asks the process to shut down (container exits with `exit_code`).
  void request_shutdown(const std::string& reason, int exit_code = 0);
  /// Fault hook: freeze / unfreeze this component's callbacks.
  CallbackGroup& callback_group() { return *ctx_.group; }

 private:
  NodeContext ctx_;
};

}  // namespace hyfcq::runtime
