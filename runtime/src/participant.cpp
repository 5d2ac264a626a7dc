#include "hyfcq/runtime/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "hyfcq/runtime/security.hpp"

namespace hyfcq::runtime {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

int resolve_domain_id(int requested) {
  if (requested >= 0) {
    if (requested > 232) throw std::invalid_argument("DDS domain id must be in [0, 232]");
    return requested;
  }
  const char* env = std::getenv("HYFCQ_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long value = std::strtol(env, &end, 10);
  if (*end != '\0' || value < 0 || value > 232) {
    throw std::invalid_argument(std::string("HYFCQ_DOMAIN_ID='") + env +
                                "' is not a domain id in [0, 232]");
  }
  return static_cast<int>(value);
}

dds::DomainParticipantQos make_localhost_participant_qos(const std::string& name,
                                                         const TransportConfig& transport) {
  dds::DomainParticipantQos qos;
  qos.name(name);
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();

  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  shm->segment_size(transport.shm_segment_bytes);
  shm->maxInitialPeersRange = transport.max_initial_peers;
  shm->healthy_check_timeout_ms(transport.shm_healthy_check_timeout_ms);
  shm->port_queue_capacity(transport.shm_port_queue_capacity);
  // SHM carries at most one segment per message; keep fragments below it.
  shm->maxMessageSize = std::min<uint32_t>(transport.shm_segment_bytes / 2, 4u * 1024u * 1024u);
  qos.transport().user_transports.push_back(shm);

  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {"127.0.0.1"};
  udp->maxInitialPeersRange = transport.max_initial_peers;
  udp->TTL = 1;
  if (transport.udp_receive_buffer_bytes > 0) {
    udp->receiveBufferSize = transport.udp_receive_buffer_bytes;
    qos.transport().listen_socket_buffer_size = transport.udp_receive_buffer_bytes;
  }
  qos.transport().user_transports.push_back(udp);

  auto& builtin = qos.wire_protocol().builtin;
  rtps::Locator_t loopback;
  loopback.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(loopback, 127, 0, 0, 1);
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(loopback);
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(loopback);
  builtin.metatrafficMulticastLocatorList.clear();
  qos.wire_protocol().default_multicast_locator_list.clear();
  // Fast discovery of peers that start late (launcher restarts), and prompt removal.
  builtin.discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(5, 0);
  builtin.discovery_config.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(1, 0);
  builtin.discovery_config.initial_announcements.count = 5;
  builtin.discovery_config.initial_announcements.period = eprosima::fastrtps::Duration_t(0, 100000000);
  return qos;
}

namespace {
eprosima::fastrtps::Duration_t to_duration(int64_t ns) {
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1'000'000'000),
                                        static_cast<uint32_t>(ns % 1'000'000'000));
}

template <typename Qos>
void apply_common(Qos& qos, const QosProfile& p) {
  qos.reliability().kind = p.reliability == Reliability::kReliable
                               ? dds::RELIABLE_RELIABILITY_QOS
                               : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = p.durability == Durability::kTransientLocal
                              ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                              : dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = std::max(1, p.history_depth);
  if (p.liveliness_lease_ns > 0) {
    qos.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = to_duration(p.liveliness_lease_ns);
  }
  qos.data_sharing().off();
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}
}  // namespace

dds::DataWriterQos make_writer_qos(const QosProfile& p) {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  apply_common(qos, p);
  if (p.liveliness_lease_ns > 0) {
    qos.liveliness().announcement_period = to_duration(p.liveliness_lease_ns / 3);
  }
  if (p.reliability == Reliability::kReliable) {
    qos.reliable_writer_qos().times.heartbeatPeriod = to_duration(100 * 1'000'000);
  }
  return qos;
}

dds::DataReaderQos make_reader_qos(const QosProfile& p) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  apply_common(qos, p);
  return qos;
}

// ---------------------------------------------------------------- InProcessBus

void InProcessBus::attach(const TopicInfo& topic, LocalSubscriber* subscriber) {
  std::vector<std::shared_ptr<const void>> replay;
  {
    std::unique_lock<std::shared_mutex> lock(mutex_);
    Entry& e = topics_[topic.dds_name];
    e.subscribers.push_back(subscriber);
    replay = e.latched;
  }
  for (const auto& m : replay) subscriber->deliver_local(m);
}

void InProcessBus::detach(const TopicInfo& topic, LocalSubscriber* subscriber) {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  auto it = topics_.find(topic.dds_name);
  if (it == topics_.end()) return;
  auto& subs = it->second.subscribers;
  subs.erase(std::remove(subs.begin(), subs.end(), subscriber), subs.end());
}

size_t InProcessBus::deliver(const TopicInfo& topic, const std::shared_ptr<const void>& message) {
  std::vector<LocalSubscriber*> targets;
  {
    std::unique_lock<std::shared_mutex> lock(mutex_);
    Entry& e = topics_[topic.dds_name];
    if (topic.qos.durability == Durability::kTransientLocal) {
      e.latched.push_back(message);
      const size_t depth = static_cast<size_t>(std::max(1, topic.qos.history_depth));
      if (e.latched.size() > depth) e.latched.erase(e.latched.begin());
    }
    targets = e.subscribers;
  }
  for (LocalSubscriber* s : targets) s->deliver_local(message);
  return targets.size();
}

size_t InProcessBus::subscriber_count(const std::string& dds_name) const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  auto it = topics_.find(dds_name);
  return it == topics_.end() ? 0 : it->second.subscribers.size();
}

void InProcessBus::add_publisher(const std::string& dds_name) {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  ++topics_[dds_name].publishers;
}

void InProcessBus::remove_publisher(const std::string& dds_name) {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  auto it = topics_.find(dds_name);
  if (it != topics_.end() && it->second.publishers > 0) --it->second.publishers;
}

size_t InProcessBus::publisher_count(const std::string& dds_name) const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  auto it = topics_.find(dds_name);
  return it == topics_.end() ? 0 : it->second.publishers;
}

// ---------------------------------------------------------------- Participant

namespace {
std::string guid_text(const rtps::GUID_t& guid) {
  std::ostringstream out;
  out << guid;
  return out.str();
}
}  // namespace

class Participant::Listener : public dds::DomainParticipantListener {
 public:
  explicit Listener(DiscoveryCallback cb) : cb_(std::move(cb)) {}

  void on_participant_discovery(dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    if (!cb_) return;
    DiscoveryEvent e{};
    using S = rtps::ParticipantDiscoveryInfo;
    if (info.status == S::DISCOVERED_PARTICIPANT) {
      e.kind = DiscoveryEvent::Kind::kParticipantDiscovered;
    } else if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
      e.kind = DiscoveryEvent::Kind::kParticipantRemoved;
    } else {
      return;
    }
    e.participant_name = info.info.m_participantName.to_string();
    e.guid = guid_text(info.info.m_guid);
    cb_(e);
  }

  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    using S = rtps::WriterDiscoveryInfo;
    report_endpoint(info, S::DISCOVERED_WRITER, DiscoveryEvent::Kind::kWriterDiscovered,
                    S::REMOVED_WRITER, DiscoveryEvent::Kind::kWriterRemoved);
  }

  void on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    using S = rtps::ReaderDiscoveryInfo;
    report_endpoint(info, S::DISCOVERED_READER, DiscoveryEvent::Kind::kReaderDiscovered,
                    S::REMOVED_READER, DiscoveryEvent::Kind::kReaderRemoved);
  }

 private:
  /// Reports a writer's or reader's arrival or removal; its other status changes (QoS changed,
  /// ignored) are not reported.
  template <typename DiscoveryInfo>
  void report_endpoint(const DiscoveryInfo& info,
                       typename DiscoveryInfo::DISCOVERY_STATUS discovered_status,
                       DiscoveryEvent::Kind discovered_kind,
                       typename DiscoveryInfo::DISCOVERY_STATUS removed_status,
                       DiscoveryEvent::Kind removed_kind) {
    if (info.status == discovered_status) {
      report(discovered_kind, info.info);
    } else if (info.status == removed_status) {
      report(removed_kind, info.info);
    }
  }

  /// Writer and reader proxies share the fields we report.
  template <typename ProxyData>
  void report(DiscoveryEvent::Kind kind, const ProxyData& data) {
    if (!cb_) return;
    DiscoveryEvent e{};
    e.kind = kind;
    e.topic_name = data.topicName().to_string();
    e.type_name = data.typeName().to_string();
    e.reliable = data.m_qos.m_reliability.kind == dds::RELIABLE_RELIABILITY_QOS;
    e.transient_local = data.m_qos.m_durability.kind == dds::TRANSIENT_LOCAL_DURABILITY_QOS;
    e.guid = guid_text(data.guid());
    cb_(e);
  }

  DiscoveryCallback cb_;
};

namespace {
/// The explicit security config, else HYFCQ_SECURITY_KEYSTORE / HYFCQ_SECURITY_ENCLAVE; the
/// enclave defaults to the participant name.
SecurityConfig resolve_security(const SecurityConfig& requested, const std::string& name) {
  SecurityConfig s = requested;
  if (s.keystore.empty()) {
    const char* ks = std::getenv(security::kKeystoreEnv);
    if (ks != nullptr && *ks != '\0') s.keystore = ks;
  }
  if (s.keystore.empty()) return s;
  if (s.enclave.empty()) {
    const char* en = std::getenv(security::kEnclaveEnv);
    s.enclave = (en != nullptr && *en != '\0') ? en : name;
  }
  return s;
}

/// Checks the enclave's files (so errors name the file and the reason, which Fast DDS's own
/// messages do not) and turns the DDS-Security plugins on. Never falls back to no security.
void enable_security(dds::DomainParticipantQos& qos, const SecurityConfig& s) {
  const security::CheckResult check = security::check_enclave(s.keystore, s.enclave);
  if (!check.ok()) {
    throw std::runtime_error("DDS-Security: enclave '" + s.enclave + "' of keystore '" +
                             s.keystore + "' is not usable: " + check.message() +
                             " (the participant is not started without protection)");
  }
  for (const auto& [key, value] : security::participant_properties(s.keystore, s.enclave)) {
    qos.properties().properties().emplace_back(key, value);
  }
}
}  // namespace

Participant::Participant(const ParticipantConfig& config, DiscoveryCallback on_discovery)
    : name_(config.name), domain_id_(resolve_domain_id(config.domain_id)) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  listener_ = std::make_unique<Listener>(std::move(on_discovery));
  const dds::StatusMask mask = dds::StatusMask::none();
  const SecurityConfig sec = resolve_security(config.transport.security, config.name);
  const std::string sec_text =
      sec.enabled() ? " with DDS-Security (enclave '" + sec.enclave + "' of '" + sec.keystore +
                          "'; Fast DDS refused the credentials, see its log above)"
                    : std::string();
  if (config.transport.kind == TransportConfig::Kind::kXmlProfile && sec.enabled()) {
    if (factory->load_XML_profiles_file(config.transport.xml_file) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot load Fast DDS XML profiles from '" +
                               config.transport.xml_file + "'");
    }
    dds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(config.transport.xml_profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("no participant profile '" + config.transport.xml_profile +
                               "' in '" + config.transport.xml_file + "'");
    }
    enable_security(qos, sec);
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(domain_id_), qos,
                                               listener_.get(), mask);
    if (participant_ == nullptr) {
      throw std::runtime_error("cannot create participant from profile '" +
                               config.transport.xml_profile + "'" + sec_text);
    }
  } else if (config.transport.kind == TransportConfig::Kind::kXmlProfile) {
    if (factory->load_XML_profiles_file(config.transport.xml_file) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot load Fast DDS XML profiles from '" +
                               config.transport.xml_file + "'");
    }
    participant_ = factory->create_participant_with_profile(
        static_cast<dds::DomainId_t>(domain_id_), config.transport.xml_profile, listener_.get(),
        mask);
    if (participant_ == nullptr) {
      throw std::runtime_error("cannot create participant from profile '" +
                               config.transport.xml_profile + "' in '" +
                               config.transport.xml_file + "'");
    }
  } else {
    dds::DomainParticipantQos qos =
        config.transport.kind == TransportConfig::Kind::kUnsafeFastDdsDefaults
            ? dds::DomainParticipantQos()
            : make_localhost_participant_qos(config.name, config.transport);
    if (config.transport.kind == TransportConfig::Kind::kNoNetwork) {
      // Keep only the shared-memory transport (no socket) and switch discovery off: nothing is
      // announced, nobody is contacted.
      auto& transports = qos.transport().user_transports;
      transports.resize(1);  // SHM, first in make_localhost_participant_qos
      auto& builtin = qos.wire_protocol().builtin;
      builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::NONE;
      builtin.initialPeersList.clear();
      builtin.metatrafficUnicastLocatorList.clear();
    }
    if (sec.enabled()) enable_security(qos, sec);
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(domain_id_), qos,
                                               listener_.get(), mask);
    if (participant_ == nullptr) {
      throw std::runtime_error("cannot create DDS participant '" + config.name + "' on domain " +
                               std::to_string(domain_id_) + sec_text);
    }
  }
  prefix_ = participant_->guid().guidPrefix;
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw std::runtime_error("cannot create DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  if (participant_ != nullptr) {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

dds::Topic* Participant::topic(const std::string& dds_name, dds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = topics_.find(dds_name);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      throw std::runtime_error("topic '" + dds_name + "' already exists with type '" +
                               it->second->get_type_name() + "', not '" + type.get_type_name() +
                               "'");
    }
    return it->second;
  }
  if (participant_->find_type(type.get_type_name()).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register type '" + type.get_type_name() + "'");
    }
  }
  dds::Topic* t = participant_->create_topic(dds_name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error(security::endpoint_error(*this, "topic", dds_name));
  topics_[dds_name] = t;
  return t;
}

void Participant::note_topic_use(const std::string& dds_name, const std::string& type_name,
                                 bool writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  TopicUse& use = topic_uses_[dds_name];
  use.type_name = type_name;
  (writer ? use.publishes : use.subscribes) = true;
}

std::map<std::string, Participant::TopicUse> Participant::topic_uses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return topic_uses_;
}

namespace security {

bool access_control_enabled(Participant& participant) {
  return rtps::PropertyPolicyHelper::find_property(participant.dds()->get_qos().properties(),
                                                   "dds.sec.access.plugin") != nullptr;
}

std::string endpoint_error(Participant& participant, const std::string& what,
                           const std::string& topic) {
  std::string text = "cannot create " + what + " for topic '" + topic + "'";
  if (access_control_enabled(participant)) {
    text += ": not permitted by the enclave's permissions (" + topic + ")";
  }
  return text;
}

}  // namespace security

}  // namespace hyfcq::runtime
