#include "octomap_binary.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hyfcq::map::detail {
namespace {

constexpr const char* kBinaryHeader = "# Octomap OcTree binary file";
constexpr int kTreeDepth = 16;          // octomap::OcTree's fixed depth
constexpr std::size_t kMaxHeaderLines = 64;

[[noreturn]] void fail(const std::string& origin, const std::string& why) {
  throw std::runtime_error(origin + ": not a valid OctoMap binary stream: " + why);
}

// Walks one node's two child-code bytes and recurses into inner children. Returns the number of
// nodes created below `depth` (children only).
class NodeWalker {
 public:
  NodeWalker(const std::vector<uint8_t>& bytes, std::size_t pos, const std::string& origin)
      : bytes_(bytes), pos_(pos), origin_(origin) {}

  uint64_t walk(int depth) {
    if (pos_ + 2 > bytes_.size()) fail(origin_, "data ends inside the node tree (truncated)");
    const uint8_t codes[2] = {bytes_[pos_], bytes_[pos_ + 1]};
    pos_ += 2;
    uint64_t count = 0;
    bool inner[8] = {false, false, false, false, false, false, false, false};
    for (int child = 0; child < 8; ++child) {
      const uint8_t byte = codes[child / 4];
      const int bit = 2 * (child % 4);
      const bool b0 = (byte >> bit) & 1U;
      const bool b1 = (byte >> (bit + 1)) & 1U;
      if (b0 || b1) ++count;
      if (b0 && b1) inner[child] = true;
    }
    for (int child = 0; child < 8; ++child) {
      if (!inner[child]) continue;
      if (depth + 1 >= kTreeDepth) fail(origin_, "inner node below the maximum tree depth");
      count += walk(depth + 1);
    }
    return count;
  }
  std::size_t position() const { return pos_; }

 private:
  const std::vector<uint8_t>& bytes_;
  std::size_t pos_;
  const std::string& origin_;
};

}  // namespace

BinaryHeader validate_octomap_binary(const std::vector<uint8_t>& bytes, const std::string& origin) {
  if (bytes.empty()) fail(origin, "empty");
  std::size_t pos = 0;
  auto next_line = [&](std::string& line) {
    line.clear();
    while (pos < bytes.size() && bytes[pos] != '\n') {
      line.push_back(static_cast<char>(bytes[pos]));
      ++pos;
    }
    if (pos >= bytes.size()) return false;
    ++pos;  // the newline
    return true;
  };

  std::string line;
  if (!next_line(line) || line.compare(0, std::string(kBinaryHeader).size(), kBinaryHeader) != 0) {
    fail(origin, std::string("first line is not \"") + kBinaryHeader + "\"");
  }
  BinaryHeader header;
  bool have_size = false;
  bool have_res = false;
  bool have_data = false;
  for (std::size_t n = 0; n < kMaxHeaderLines; ++n) {
    if (!next_line(line)) fail(origin, "header ends before the \"data\" line");
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string token;
    in >> token;
    if (token == "data") {
      have_data = true;
      break;
    }
    if (token == "id") {
      in >> header.id;
    } else if (token == "size") {
      long long size = -1;
      in >> size;
      if (!in || size < 0) fail(origin, "bad \"size\" line");
      header.node_count = static_cast<uint64_t>(size);
      have_size = true;
    } else if (token == "res") {
      in >> header.resolution_m;
      if (!in || !std::isfinite(header.resolution_m) || header.resolution_m <= 0.0) {
        fail(origin, "bad \"res\" line");
      }
      have_res = true;
    } else {
      fail(origin, "unknown header line \"" + line.substr(0, 40) + "\"");
    }
  }
  if (!have_data) fail(origin, "no \"data\" line in the header");
  if (header.id != "OcTree") fail(origin, "tree type \"" + header.id + "\" is not OcTree");
  if (!have_size || !have_res) fail(origin, "header lacks \"size\" or \"res\"");

  header.data_offset = pos;
  if (header.node_count == 0) return header;
  NodeWalker walker(bytes, pos, origin);
  const uint64_t nodes = 1 + walker.walk(0);
  if (nodes != header.node_count) {
    fail(origin, "header says " + std::to_string(header.node_count) + " nodes, data holds " +
                     std::to_string(nodes));
  }
  return header;
}

namespace {

// Pre-order: the node's two child-code bytes, then the inner children in order.
void write_node(const octomap::OcTree& tree, const octomap::OcTreeNode* node,
                std::vector<uint8_t>& out) {
  uint8_t codes[2] = {0, 0};
  for (unsigned child = 0; child < 8; ++child) {
    if (!tree.nodeChildExists(node, child)) continue;
    const octomap::OcTreeNode* c = tree.getNodeChild(node, child);
    const unsigned bit = 2 * (child % 4);
    uint8_t code;
    if (tree.nodeHasChildren(c)) {
      code = 0b11;
    } else if (tree.isNodeOccupied(c)) {
      code = 0b10;  // bit 2i clear, bit 2i+1 set
    } else {
      code = 0b01;  // bit 2i set
    }
    codes[child / 4] = static_cast<uint8_t>(codes[child / 4] | (code << bit));
  }
  out.push_back(codes[0]);
  out.push_back(codes[1]);
  for (unsigned child = 0; child < 8; ++child) {
    if (!tree.nodeChildExists(node, child)) continue;
    const octomap::OcTreeNode* c = tree.getNodeChild(node, child);
    if (tree.nodeHasChildren(c)) write_node(tree, c, out);
  }
}

}  // namespace

std::vector<uint8_t> write_octomap_binary(const octomap::OcTree& tree) {
  std::ostringstream header;
  header << kBinaryHeader << "\n# written by hyfcq_map\n";
  header << "id " << tree.getTreeType() << "\n";
  header << "size " << tree.size() << "\n";
  header << "res " << std::setprecision(std::numeric_limits<double>::max_digits10)
         << tree.getResolution() << "\n";
  header << "data\n";
  const std::string h = header.str();
  std::vector<uint8_t> out(h.begin(), h.end());
  if (tree.getRoot() != nullptr) {
    out.reserve(out.size() + tree.size() / 4 + 2);
    write_node(tree, tree.getRoot(), out);
  }
  return out;
}

}  // namespace hyfcq::map::detail
