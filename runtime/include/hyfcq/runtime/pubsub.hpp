#pragma once
/// @file Typed publishers and subscriptions.
///
/// Delivery between components of the same process goes through the InProcessBus (no
/// serialization, no DDS write when nobody outside the process listens). DDS carries the
/// message when a reader in another participant is matched, or always for transient-local
/// topics (so late joiners get the latest sample). Samples that DDS delivers from this
/// process's own writers are ignored by its readers, so nothing arrives twice.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "hyfcq/runtime/executor.hpp"
#include "hyfcq/runtime/fault.hpp"
#include "hyfcq/runtime/participant.hpp"
#include "hyfcq/runtime/topic_registry.hpp"

namespace hyfcq::runtime {

namespace detail {

/// Untyped DataWriter with remote-match tracking.
class WriterCore {
 public:
  WriterCore(Participant& participant, const TopicInfo& topic,
             eprosima::fastdds::dds::TypeSupport type);
  ~WriterCore();
  /// True if DDS must carry the sample (remote readers matched or transient-local topic).
  bool needs_dds_write() const;
  bool write(void* sample);
  int remote_reader_count() const { return remote_readers_.load(); }
  const TopicInfo& topic() const { return topic_; }
  Participant& participant() { return participant_; }

 private:
  class Listener;
  Participant& participant_;
  const TopicInfo& topic_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DataWriter* writer_{nullptr};
  std::atomic<int> remote_readers_{0};
};

/// What a typed subscription needs from the untyped core.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  /// Takes every available sample from the reader (DDS thread).
  virtual void on_dds_data(eprosima::fastdds::dds::DataReader* reader) = 0;
  virtual void on_liveliness(bool alive) = 0;
};

/// Untyped DataReader; forwards DDS callbacks to a SampleSink.
class ReaderCore {
 public:
  ReaderCore(Participant& participant, const TopicInfo& topic,
             eprosima::fastdds::dds::TypeSupport type, SampleSink* sink);
  ~ReaderCore();

 private:
  class Listener;
  Participant& participant_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DataReader* reader_{nullptr};
};

/// True if the sample came from a writer of this process's participant.
bool from_participant(const Participant& participant, const eprosima::fastdds::dds::SampleInfo& info);

/// Serializes with a generated TopicDataType, flips bytes, deserializes (fault hook).
/// Returns false if the corrupted payload no longer deserializes.
bool corrupt_roundtrip(eprosima::fastdds::dds::TopicDataType& type, FaultInjector& injector,
                       const void* in, void* out);

}  // namespace detail

/// Counters of one subscription (readable from any thread).
struct SubscriptionStats {
  std::atomic<uint64_t> received_local{0};
  std::atomic<uint64_t> received_dds{0};
  std::atomic<uint64_t> ignored_own{0};
  std::atomic<uint64_t> corrupt_rejected{0};
  std::atomic<uint64_t> deadline_missed{0};
};

/// Publishes messages of type M on one topic.
template <typename M>
class Publisher {
 public:
  Publisher() = default;
  Publisher(std::unique_ptr<detail::WriterCore> core) : core_(std::move(core)) {}

  /// Publishes a copy of `message` (in-process subscribers share that copy).
  void publish(const M& message) { publish(std::make_shared<const M>(message)); }
  void publish(M&& message) { publish(std::make_shared<const M>(std::move(message))); }
  void publish(const std::shared_ptr<const M>& message) {
    core_->participant().bus().deliver(core_->topic(), message);
    if (core_->needs_dds_write()) core_->write(const_cast<M*>(message.get()));
    ++published_;
  }
  int remote_reader_count() const { return core_ ? core_->remote_reader_count() : 0; }
  uint64_t published() const { return published_; }
  explicit operator bool() const { return static_cast<bool>(core_); }

 private:
  std::unique_ptr<detail::WriterCore> core_;
  uint64_t published_{0};
};

/// Options of a subscription. Callbacks run on the component's callback group.
struct SubscriptionOptions {
  /// Called when no sample arrived for `deadline_ns` (counted from the first sample);
  /// argument: total missed periods. deadline_ns < 0 takes the topic table's deadline.
  std::function<void(uint64_t)> on_deadline_missed;
  int64_t deadline_ns{-1};
  /// Called when the writers' liveliness changes (true = at least one alive writer).
  std::function<void(bool)> on_liveliness_changed;
};

/// Everything a subscription needs from its node.
struct SubscriptionContext {
  Participant* participant;
  Executor* executor;
  std::shared_ptr<CallbackGroup> group;
  const FaultSpec* fault;  ///< nullptr: no fault hooks
  std::string component;
};

/// Receives messages of type M; the callback runs on the owning component's group.
template <typename M>
class Subscription final : public LocalSubscriber, public detail::SampleSink {
 public:
  using Callback = std::function<void(const M&)>;

  Subscription(const SubscriptionContext& ctx, const TopicInfo& topic,
               eprosima::fastdds::dds::TypeSupport type, Callback callback,
               SubscriptionOptions options)
      : ctx_(ctx), topic_(topic), type_(type), state_(std::make_shared<State>()) {
    state_->callback = std::move(callback);
    state_->options = std::move(options);
    state_->stats = &stats_;
    if (ctx_.fault) {
      injector_ = std::make_unique<FaultInjector>(*ctx_.fault, ctx_.component + "/" + topic.name);
    }
    const int64_t deadline =
        state_->options.deadline_ns >= 0 ? state_->options.deadline_ns : topic.qos.deadline_ns;
    if (deadline > 0 && state_->options.on_deadline_missed) {
      std::weak_ptr<State> weak = state_;
      const Clock* clock = &ctx_.executor->clock();
      deadline_timer_ = ctx_.executor->add_timer(ctx_.group, deadline, [weak, clock, deadline] {
        auto s = weak.lock();
        if (!s || s->last_rx_ns < 0) return;
        if (clock->now_ns() - s->last_rx_ns > deadline) {
          const uint64_t total = ++s->stats->deadline_missed;
          s->options.on_deadline_missed(total);
        }
      });
    }
    ctx_.participant->bus().attach(topic_, this);
    reader_ = std::make_unique<detail::ReaderCore>(*ctx_.participant, topic_, type_, this);
  }

  ~Subscription() override {
    reader_.reset();  // no more DDS callbacks
    ctx_.participant->bus().detach(topic_, this);
    deadline_timer_.cancel();
  }
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;

  const SubscriptionStats& stats() const { return stats_; }
  const FaultInjector* fault_injector() const { return injector_.get(); }

  void deliver_local(const std::shared_ptr<const void>& message) override {
    ++stats_.received_local;
    dispatch(std::static_pointer_cast<const M>(message));
  }

  void on_dds_data(eprosima::fastdds::dds::DataReader* reader) override {
    for (;;) {
      auto sample = std::make_shared<M>();
      eprosima::fastdds::dds::SampleInfo info;
      if (reader->take_next_sample(sample.get(), &info) != ReturnCode_t::RETCODE_OK) break;
      if (!info.valid_data) continue;
      if (detail::from_participant(*ctx_.participant, info)) {
        ++stats_.ignored_own;
        continue;
      }
      ++stats_.received_dds;
      dispatch(std::move(sample));
    }
  }

  void on_liveliness(bool alive) override {
    if (!state_->options.on_liveliness_changed) return;
    // DDS asserts AUTOMATIC liveliness of a writer only while it writes; writers of this
    // process deliver through the in-process bus and are alive as long as they exist.
    if (!alive && ctx_.participant->bus().publisher_count(topic_.dds_name) > 0) return;
    std::shared_ptr<State> s = state_;
    ctx_.executor->post(ctx_.group, [s, alive] { s->options.on_liveliness_changed(alive); });
  }

 private:
  struct State {
    Callback callback;
    SubscriptionOptions options;
    SubscriptionStats* stats{nullptr};
    int64_t last_rx_ns{-1};  // executor clock, touched only on the group
  };

  void dispatch(std::shared_ptr<const M> message) {
    int copies = 1;
    int64_t delay_ns = 0;
    if (injector_) {
      const FaultDecision d = injector_->decide();
      if (d.drop) return;
      copies = d.copies;
      delay_ns = d.delay_ns;
      if (d.corrupt) {
        auto corrupted = std::make_shared<M>();
        if (!detail::corrupt_roundtrip(*type_.get(), *injector_, message.get(), corrupted.get())) {
          ++stats_.corrupt_rejected;
          return;
        }
        message = std::move(corrupted);
      }
    }
    std::shared_ptr<State> s = state_;
    const Clock* clock = &ctx_.executor->clock();
    auto work = [s, message, clock] {
      s->last_rx_ns = clock->now_ns();
      s->callback(*message);
    };
    for (int i = 0; i < copies; ++i) {
      if (delay_ns > 0) {
        ctx_.executor->post_after(ctx_.group, delay_ns, work);
      } else {
        ctx_.executor->post(ctx_.group, work);
      }
    }
  }

  SubscriptionContext ctx_;
  const TopicInfo& topic_;
  eprosima::fastdds::dds::TypeSupport type_;
  std::shared_ptr<State> state_;
  SubscriptionStats stats_;
  std::unique_ptr<FaultInjector> injector_;
  TimerHandle deadline_timer_;
  std::unique_ptr<detail::ReaderCore> reader_;
};

template <typename M>
using SubscriptionPtr = std::unique_ptr<Subscription<M>>;

}  // namespace hyfcq::runtime
