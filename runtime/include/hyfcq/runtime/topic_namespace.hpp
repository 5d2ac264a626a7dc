#pragma once
/// @file PX4 topic namespaces and the PX4 topics only the bridge uses (part of the topic table
/// in topics.cpp / all_topics(); declared here so that adding them does not touch topics.hpp).
#include <deque>
#include <string>
#include <string_view>

#include "hyfcq/runtime/topics.hpp"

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

namespace topics {
// VIO odometry (world ENU / body FLU) that the bridge forwards to PX4's external vision input.
extern const TopicInfo kVioOdometry_info;
inline const Topic<m::Odometry, m::OdometryPubSubType> kVioOdometry{&kVioOdometry_info};
// PX4 v1.14 subscribes fmu/in/vehicle_visual_odometry (dds_topics.yaml): EKF2 external vision.
extern const TopicInfo kPx4VisualOdometry_info;
inline const Topic<px4::VehicleOdometry, px4::VehicleOdometryPubSubType> kPx4VisualOdometry{
    &kPx4VisualOdometry_info};
}  // namespace topics

}  // namespace hyfcq::runtime
