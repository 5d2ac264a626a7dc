#pragma once
// Internal: structural validation of OctoMap binary (.bt) streams before handing them to
// octomap::OcTree::readBinary, which trusts its input (it reads uninitialized bytes past the end
// of a truncated stream, and prints debug output on every read).
#include <cstdint>
#include <string>
#include <vector>

namespace octomap {
class OcTree;
}  // namespace octomap

namespace hyfcq::map::detail {

/// Header facts of a validated stream.
struct BinaryHeader {
  std::string id;
  uint64_t node_count{0};
  double resolution_m{0.0};
  std::size_t data_offset{0};  ///< first byte after the "data" line
};

/// Parses the header and walks the node bit structure of an OctoMap binary stream.
/// @throws std::runtime_error starting with `origin` and naming the problem.
BinaryHeader validate_octomap_binary(const std::vector<uint8_t>& bytes, const std::string& origin);

/// Writes `tree` in OctoMap's binary format (what OcTree::writeBinaryConst produces, with the
/// resolution at full precision and without its debug output).
std::vector<uint8_t> write_octomap_binary(const octomap::OcTree& tree);

}  // namespace hyfcq::map::detail
