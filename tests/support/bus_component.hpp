#pragma once
/// @file Test helper: the base of the scripted components of the bus tests. It owns the
/// publishers, subscriptions and timers a test component creates on its node, so a fake or a
/// recorder declares what it talks to in its constructor instead of one member per handle.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "hyfcq/runtime/component.hpp"

namespace hyfcq::testing {

/// Base of a scripted test component: derive, and advertise, subscribe and start timers in the
/// constructor.
class BusComponent : public runtime::Component {
 public:
  /// Called with the counters and the fault hook (nullptr if none) of one subscription.
  using SubscriptionVisitor =
      std::function<void(const runtime::SubscriptionStats&, const runtime::FaultInjector*)>;

 protected:
  explicit BusComponent(runtime::Node& node) : node_(node) {}

  /// The node this component was made on.
  runtime::Node& node() const { return node_; }
  /// The node's clock [ns] (simulated in lockstep).
  int64_t now_ns() const { return node_.now_ns(); }

  /// Creates a publisher on each of `topics` (in this order), owned by this component.
  template <typename... Topics>
  void advertise(const Topics&... topics) {
    (add_publisher(topics), ...);
  }

  /// Publishes `message` on `topic` (advertised before).
  /// @throws std::logic_error if `topic` was not advertised.
  template <typename M, typename P>
  void publish(const runtime::Topic<M, P>& topic, const M& message) {
    const auto it = publishers_.find(topic.info);
    if (it == publishers_.end()) throw std::logic_error("not advertised: " + topic.info->name);
    static_cast<runtime::Publisher<M>*>(it->second.get())->publish(message);
  }

  /// Subscribes `on_message` to `topic` for this component's lifetime.
  template <typename M, typename P>
  void subscribe(const runtime::Topic<M, P>& topic,
                 typename runtime::Subscription<M>::Callback on_message,
                 runtime::SubscriptionOptions options = {}) {
    std::shared_ptr<runtime::Subscription<M>> subscription =
        node_.create_subscription(topic, std::move(on_message), std::move(options));
    subscriptions_.push_back(
        {subscription, &subscription->stats(), subscription->fault_injector()});
  }

  /// Calls `tick` every `period_ns` of the node's clock, on this component's callback group.
  void every(int64_t period_ns, std::function<void()> tick) {
    timers_.push_back(node_.create_timer(period_ns, std::move(tick)));
  }

  /// Visits every subscription of this component, in the order they were made.
  void for_each_subscription(const SubscriptionVisitor& visit) const {
    for (const Subscribed& s : subscriptions_) visit(*s.stats, s.fault_injector);
  }

 private:
  struct Subscribed {
    std::shared_ptr<void> handle;
    const runtime::SubscriptionStats* stats;
    const runtime::FaultInjector* fault_injector;
  };

  template <typename M, typename P>
  void add_publisher(const runtime::Topic<M, P>& topic) {
    publishers_[topic.info] =
        std::make_shared<runtime::Publisher<M>>(node_.create_publisher(topic));
  }

  runtime::Node& node_;
  // Destroyed in reverse: timers first, then subscriptions, then publishers.
  std::map<const runtime::TopicInfo*, std::shared_ptr<void>> publishers_;
  std::vector<Subscribed> subscriptions_;
  std::vector<runtime::TimerHandle> timers_;
};

/// A test component with a single subscription: every message on its topic goes to a handler
/// that is also given the component's node (its name, its clock).
template <typename M>
class Listener final : public BusComponent {
 public:
  /// Gets the component's node and each message.
  using Handler = std::function<void(runtime::Node&, const M&)>;

  /// Subscribes `on_message` to `topic` with the subscription `options`.
  template <typename P>
  Listener(runtime::Node& node, const runtime::Topic<M, P>& topic, Handler on_message,
           runtime::SubscriptionOptions options = {})
      : BusComponent(node) {
    subscribe(
        topic,
        [this, on_message = std::move(on_message)](const M& m) { on_message(this->node(), m); },
        std::move(options));
  }
};

/// Registers under `plugin` a Listener on `topic` (a topic of the table: it lives as long as the
/// process) that passes every message to `on_message`, with the subscription `options`.
template <typename M, typename P>
runtime::ComponentRegistrar register_listener(const char* plugin, const runtime::Topic<M, P>& topic,
                                              typename Listener<M>::Handler on_message,
                                              runtime::SubscriptionOptions options = {}) {
  const runtime::Topic<M, P>* topic_of_table = &topic;
  return runtime::ComponentRegistrar(plugin, [topic_of_table, on_message = std::move(on_message),
                                              options = std::move(options)](runtime::Node& node) {
    return std::make_unique<Listener<M>>(node, *topic_of_table, on_message, options);
  });
}

}  // namespace hyfcq::testing
