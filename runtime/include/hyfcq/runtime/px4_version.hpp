#pragma once
/// @file The PX4 message version the px4_msgs IDL (idl/px4_msgs/px4.idl) follows.
namespace hyfcq::runtime {
/// px4_msgs branch whose field layouts idl/px4_msgs/px4.idl reproduces.
constexpr const char* kPx4MsgsVersion = "release/1.14";
}  // namespace hyfcq::runtime
