// The one translation unit that includes PCL.
#include "hyfcq/map/pcd_io.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace hyfcq::map {
namespace {

[[noreturn]] void fail_load(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": cannot load PCD file: " + why);
}

bool has_field(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  for (const auto& f : cloud.fields) {
    if (f.name == name) return true;
  }
  return false;
}

constexpr std::size_t kMaxHeaderLines = 64;

// PCL's reader trusts its input (it crashes on some garbage headers), so the header is checked
// here first: known keys, consistent field lists, POINTS = WIDTH × HEIGHT > 0, and for binary
// data a file long enough to hold every point.
void check_header(const std::string& path, std::uintmax_t file_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_load(path, "cannot open for reading");
  std::vector<std::string> fields;
  std::vector<int> sizes;
  std::vector<int> counts;
  std::size_t types = 0;
  long long width = -1;
  long long height = 1;
  long long points = -1;
  std::string data;
  std::string line;
  for (std::size_t n = 0; n < kMaxHeaderLines && data.empty(); ++n) {
    if (!std::getline(in, line)) fail_load(path, "corrupt header (ends before DATA)");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS") {
      for (std::string w; words >> w;) fields.push_back(w);
    } else if (key == "SIZE" || key == "COUNT") {
      auto& list = key == "SIZE" ? sizes : counts;
      for (int v; words >> v;) list.push_back(v);
      if (!words.eof()) fail_load(path, "corrupt header (bad " + key + " line)");
    } else if (key == "TYPE") {
      for (std::string w; words >> w;) {
        if (w != "F" && w != "I" && w != "U") fail_load(path, "corrupt header (bad TYPE " + w + ")");
        ++types;
      }
    } else if (key == "WIDTH") {
      words >> width;
    } else if (key == "HEIGHT") {
      words >> height;
    } else if (key == "POINTS") {
      words >> points;
    } else if (key == "DATA") {
      words >> data;
      if (data.empty()) data = "?";
    } else {
      fail_load(path, "corrupt header (unknown line \"" + line.substr(0, 32) + "\")");
    }
    if (words.fail() && !words.eof()) fail_load(path, "corrupt header (bad " + key + " value)");
  }
  if (data.empty()) fail_load(path, "corrupt header (no DATA line)");
  if (data != "ascii" && data != "binary" && data != "binary_compressed") {
    fail_load(path, "corrupt header (unknown DATA format \"" + data + "\")");
  }
  if (fields.empty() || sizes.size() != fields.size() || types != fields.size() ||
      (!counts.empty() && counts.size() != fields.size())) {
    fail_load(path, "corrupt header (FIELDS, SIZE, TYPE and COUNT disagree)");
  }
  if (counts.empty()) counts.assign(fields.size(), 1);
  std::size_t point_bytes = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if ((sizes[i] != 1 && sizes[i] != 2 && sizes[i] != 4 && sizes[i] != 8) || counts[i] < 1) {
      fail_load(path, "corrupt header (bad SIZE or COUNT of field " + fields[i] + ")");
    }
    point_bytes += static_cast<std::size_t>(sizes[i]) * static_cast<std::size_t>(counts[i]);
  }
  if (width < 0 || height < 1 || points < 0 || points != width * height) {
    fail_load(path, "corrupt header (POINTS, WIDTH and HEIGHT disagree)");
  }
  if (points == 0) fail_load(path, "file is empty (0 points)");
  const auto header_bytes = static_cast<std::uintmax_t>(in.tellg());
  const std::uintmax_t body = file_bytes > header_bytes ? file_bytes - header_bytes : 0;
  if (data == "binary" && body < static_cast<std::uintmax_t>(points) * point_bytes) {
    fail_load(path, "corrupt data (truncated: " + std::to_string(body) + " bytes for " +
                        std::to_string(points) + " points of " + std::to_string(point_bytes) +
                        " bytes)");
  }
  if (data == "binary_compressed") {
    std::uint32_t sizes_le[2] = {0, 0};
    if (body < sizeof(sizes_le) || !in.read(reinterpret_cast<char*>(sizes_le), sizeof(sizes_le)) ||
        body - sizeof(sizes_le) < sizes_le[0] ||
        sizes_le[1] != static_cast<std::uintmax_t>(points) * point_bytes) {
      fail_load(path, "corrupt data (bad compressed block)");
    }
  }
}

}  // namespace

PointList load_pcd(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail_load(path, "file does not exist");
  if (!std::filesystem::is_regular_file(path, ec)) fail_load(path, "not a regular file");
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) fail_load(path, "cannot read file size (" + ec.message() + ")");
  if (bytes == 0) fail_load(path, "file is empty");
  check_header(path, bytes);

  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  int status = -1;
  try {
    status = reader.read(path, blob);
  } catch (const std::exception& e) {
    fail_load(path, std::string("corrupt file (") + e.what() + ")");
  }
  if (status < 0) fail_load(path, "corrupt or unreadable header or data (PCL status " +
                                      std::to_string(status) + ")");
  if (!has_field(blob, "x") || !has_field(blob, "y") || !has_field(blob, "z")) {
    fail_load(path, "no x, y, z fields");
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  try {
    pcl::fromPCLPointCloud2(blob, cloud);
  } catch (const std::exception& e) {
    fail_load(path, std::string("cannot convert points (") + e.what() + ")");
  }
  PointList out;
  out.reserve(cloud.size());
  for (const auto& p : cloud) {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) {
      out.emplace_back(p.x, p.y, p.z);
    }
  }
  if (out.empty()) fail_load(path, "file holds no finite points");
  return out;
}

void save_pcd(const std::string& path, const PointList& points_m) {
  if (points_m.empty()) {
    throw std::invalid_argument(path + ": refusing to write a PCD file with no points");
  }
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
    throw std::runtime_error(path + ": cannot write PCD file: directory " + parent.string() +
                             " does not exist");
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.reserve(points_m.size());
  for (const auto& p : points_m) cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = false;
  int status = -1;
  try {
    pcl::PCDWriter writer;
    status = writer.writeBinary(path, cloud);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write PCD file: " + e.what());
  }
  if (status < 0) throw std::runtime_error(path + ": cannot write PCD file");
}

}  // namespace hyfcq::map
