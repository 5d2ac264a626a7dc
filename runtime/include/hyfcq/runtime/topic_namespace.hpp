#pragma once
/// @file DDS namespaces for topics: a copy of a table entry whose DDS name carries a namespace
/// (e.g. PX4's uxrce_dds_client `-n NS`).
#include <deque>
#include <string>
#include <string_view>

#include "hyfcq/runtime/topic_registry.hpp"

namespace hyfcq::runtime {

/// A copy of `info` whose DDS name carries the namespace `ns` after "rt/": a PX4 started with
/// `-n NS` (uxrce_dds_client namespace) publishes "rt/NS/fmu/out/...". Empty `ns`: unchanged.
/// The caller owns the copy and builds a typed handle on it (`Topic<M, P>{&copy}`); it must
/// outlive the endpoints made from it.
inline TopicInfo with_dds_namespace(const TopicInfo& info, std::string_view ns) {
  TopicInfo out = info;
  constexpr std::string_view kRosPrefix = "rt/";
  if (!ns.empty() && out.dds_name.compare(0, kRosPrefix.size(), kRosPrefix) == 0) {
    out.dds_name = std::string(kRosPrefix) + std::string(ns) + "/" +
                   out.dds_name.substr(kRosPrefix.size());
  }
  return out;
}

/// Makes namespaced copies of PX4 topics and keeps them alive (stable addresses) for the
/// endpoints of one component.
class NamespacedTopics {
 public:
  explicit NamespacedTopics(std::string ns) : ns_(std::move(ns)) {}
  const std::string& ns() const { return ns_; }
  /// `topic` with this namespace ("" -> the same DDS name).
  template <typename M, typename P>
  Topic<M, P> operator()(const Topic<M, P>& topic) {
    infos_.push_back(with_dds_namespace(*topic.info, ns_));
    return Topic<M, P>{&infos_.back()};
  }

 private:
  std::string ns_;
  std::deque<TopicInfo> infos_;
};

}  // namespace hyfcq::runtime
