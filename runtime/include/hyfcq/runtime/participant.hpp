#pragma once
/// @file The process's DDS participant (one per process), built localhost-only by default,
/// plus the in-process bus that delivers messages between components of the same process
/// without going through DDS.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "hyfcq/runtime/qos.hpp"
#include "hyfcq/runtime/topic_registry.hpp"

namespace hyfcq::runtime {

/// DDS-Security for a participant (sros2-like keystore, see `hyfcq security --help`).
/// Empty keystore: no security, unless HYFCQ_SECURITY_KEYSTORE is set in the environment
/// (then HYFCQ_SECURITY_ENCLAVE names the enclave; default: the participant name).
struct SecurityConfig {
  std::string keystore;  ///< keystore directory made by `hyfcq security init`
  std::string enclave;   ///< enclave (process identity) inside the keystore
  bool enabled() const { return !keystore.empty(); }
};

/// How the participant reaches others.
struct TransportConfig {
  enum class Kind {
    kLocalhost,  ///< default: SHM + UDPv4 on 127.0.0.1 only, initial peers 127.0.0.1, no multicast
    kXmlProfile,  ///< opt-in: a Fast DDS XML profile (LAN, Discovery Server) from deploy/
    /// No network and no discovery: shared memory only, no announcements, no peers. For tools
    /// that build components without running them (--describe, --describe-topics).
    kNoNetwork,
    /// Fast DDS's own defaults (multicast on every interface). Never use it on these machines:
    /// it exists only as the positive control of the loopback-only packet-capture test.
    kUnsafeFastDdsDefaults
  };
  Kind kind{Kind::kLocalhost};
  std::string xml_file;      ///< for kXmlProfile
  std::string xml_profile;   ///< participant profile name in that file
  uint32_t shm_segment_bytes{16u * 1024u * 1024u};  ///< SHM segment; large samples need > 512 KiB
  uint32_t max_initial_peers{32};  ///< participant ids probed on 127.0.0.1 (>= 16 processes)
  /// SHM port health check [ms] (Fast DDS's default). A listener silent for longer than this
  /// (a process stopped by SIGSTOP or a debugger) has its port marked broken, and the next
  /// sender re-creates the port: with Fast DDS 2.9.1 the stopped process then never hears that
  /// sender again (a one-way cut: the mode manager, stopped 1.84 s, lost the planner for good;
  /// the stack holds safely). A longer check was tried (5 s) and is worse: after a crash and a
  /// restart, senders keep writing into the dead process's port until the check expires, so a
  /// restarted planner or bridge is deaf for seconds (the planner missed its re-plan requests;
  /// the restarted bridge, deaf to the aerial tracker, sent zero thrust). A restarted process is
  /// deaf for about this long after the crash, less its restart back-off (2 s in deploy/faults).
  uint32_t shm_healthy_check_timeout_ms{1000};
  /// Messages a participant's SHM port queues for a listener that is behind (Fast DDS's
  /// default); a full port drops the message (reliable samples are repaired).
  uint32_t shm_port_queue_capacity{512};
  /// UDP receive socket buffer [bytes] (0 = the OS default, 208 KiB here; capped by
  /// net.core.rmem_max). Best-effort samples between processes arrive over UDP loopback, and a
  /// reader that falls behind for longer than this buffer lasts loses them (`hyfcq record`).
  uint32_t udp_receive_buffer_bytes{0};
  SecurityConfig security;  ///< DDS-Security (off by default)
};

/// Participant settings. domain_id < 0 means: HYFCQ_DOMAIN_ID from the environment, else 0.
struct ParticipantConfig {
  std::string name{"hyfcq"};
  int domain_id{-1};
  TransportConfig transport;
};

/// Resolves the domain id (explicit, else HYFCQ_DOMAIN_ID, else 0). Throws on a bad value.
int resolve_domain_id(int requested);

/// The localhost-only participant QoS this project uses by default (pure function, tested).
eprosima::fastdds::dds::DomainParticipantQos make_localhost_participant_qos(
    const std::string& name, const TransportConfig& transport);
eprosima::fastdds::dds::DataWriterQos make_writer_qos(const QosProfile& profile);
eprosima::fastdds::dds::DataReaderQos make_reader_qos(const QosProfile& profile);

/// Receives messages delivered in-process (same participant) for one topic.
class LocalSubscriber {
 public:
  virtual ~LocalSubscriber() = default;
  /// Called with a pointer to a message of the topic's type.
  virtual void deliver_local(const std::shared_ptr<const void>& message) = 0;
};

/// Delivers messages between the components of one process without serialization.
/// Keeps the last `depth` messages of transient-local topics for late local subscribers.
class InProcessBus {
 public:
  void attach(const TopicInfo& topic, LocalSubscriber* subscriber);
  void detach(const TopicInfo& topic, LocalSubscriber* subscriber);
  /// Delivers to every local subscriber of the topic; returns how many got it.
  size_t deliver(const TopicInfo& topic, const std::shared_ptr<const void>& message);
  size_t subscriber_count(const std::string& dds_name) const;
  /// Local publishers of a topic: a writer in this process is alive while it exists, whatever
  /// DDS liveliness (asserted only by DDS writes) says.
  void add_publisher(const std::string& dds_name);
  void remove_publisher(const std::string& dds_name);
  size_t publisher_count(const std::string& dds_name) const;

 private:
  struct Entry {
    size_t publishers{0};
    std::vector<LocalSubscriber*> subscribers;
    std::vector<std::shared_ptr<const void>> latched;  // transient-local history
  };
  mutable std::shared_mutex mutex_;
  std::map<std::string, Entry> topics_;
};

/// Observer of DDS discovery (for `hyfcq topic list` and the recorder).
struct DiscoveryEvent {
  enum class Kind { kWriterDiscovered, kWriterRemoved, kReaderDiscovered, kReaderRemoved,
                    kParticipantDiscovered, kParticipantRemoved };
  Kind kind;
  std::string topic_name;
  std::string type_name;
  std::string participant_name;  ///< for participant events
  bool reliable{false};
  bool transient_local{false};
  std::string guid;
};
using DiscoveryCallback = std::function<void(const DiscoveryEvent&)>;

/// RAII owner of the process's DomainParticipant, its Publisher/Subscriber, topics and types.
class Participant {
 public:
  /// @throws std::runtime_error if the participant cannot be created (message says why).
  explicit Participant(const ParticipantConfig& config, DiscoveryCallback on_discovery = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* dds() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  InProcessBus& bus() { return bus_; }
  int domain_id() const { return domain_id_; }
  const std::string& name() const { return name_; }
  /// The 12-byte GUID prefix of this participant (samples from it are "local").
  const eprosima::fastrtps::rtps::GuidPrefix_t& guid_prefix() const { return prefix_; }

  /// Registers `type` (once per name) and returns the topic (created once per name).
  /// @throws std::runtime_error on a type mismatch with an existing topic.
  eprosima::fastdds::dds::Topic* topic(const std::string& dds_name,
                                       eprosima::fastdds::dds::TypeSupport type);

  /// How this participant uses a topic (recorded when writers/readers are created); the
  /// security tooling derives a process's permissions from it.
  struct TopicUse {
    std::string type_name;
    bool publishes{false};
    bool subscribes{false};
  };
  void note_topic_use(const std::string& dds_name, const std::string& type_name, bool writer);
  /// DDS topic name -> use, for every topic a writer or reader was created on.
  std::map<std::string, TopicUse> topic_uses() const;

 private:
  class Listener;
  std::string name_;
  int domain_id_{0};
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_{nullptr};
  eprosima::fastdds::dds::Publisher* publisher_{nullptr};
  eprosima::fastdds::dds::Subscriber* subscriber_{nullptr};
  eprosima::fastrtps::rtps::GuidPrefix_t prefix_;
  mutable std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::map<std::string, TopicUse> topic_uses_;
  InProcessBus bus_;
};

}  // namespace hyfcq::runtime
