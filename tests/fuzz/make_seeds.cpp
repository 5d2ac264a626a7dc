// Writes the seed corpora of the fuzz targets from the repository's own inputs:
//   fuzz_idl_parser/      the embedded (self-contained) IDL files and the edge-case IDL
//   fuzz_cdr_codec/       per type: a default and a filled sample (byte 0 = type index)
//   fuzz_yaml_params/     config/*.yaml
//   fuzz_yaml_loaders/    config/systems/*.yaml (byte 0 = 0), deploy/*.yaml (byte 0 = 1)
//   fuzz_mcap_reader/     small recordings written by McapWriter (zstd, plain, cut short)
// usage: fuzz_make_seeds OUT_DIR [--large]   (--large: also a bigger recording, not committed)
// The committed corpora under tests/fuzz/corpus/ were made with
//   build/bin/fuzz_make_seeds tests/fuzz/corpus
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "embedded_idl.hpp"
#include "fuzz_support.hpp"
#include "hyfcq/introspection/introspection.hpp"
#include "hyfcq/mcap/writer.hpp"

namespace {
namespace fs = std::filesystem;
using namespace hyfcq::introspection;

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  hyfcq::fuzz::write_file(path, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

std::string file_stem(const std::string& relative) {
  std::string s;
  for (std::size_t i = 0; i < relative.size(); ++i) {
    if (relative.compare(i, 2, "::") == 0) {
      s += '.';
      ++i;
    } else {
      s += relative[i] == '/' ? '_' : relative[i];
    }
  }
  return s;
}

/// YAML for a value with every field set: numbers 1, strings "ab", sequences of 2 elements.
YAML::Node filled(const TypeRegistry& registry, const TypeSpec& type) {
  switch (type.kind) {
    case TypeSpec::Kind::kPrimitive:
      return YAML::Node(type.primitive == Primitive::kBool ? "true" : "1");
    case TypeSpec::Kind::kString:
      return YAML::Node(type.bound == 1 ? "a" : "ab");
    case TypeSpec::Kind::kSequence:
    case TypeSpec::Kind::kArray: {
      YAML::Node list(YAML::NodeType::Sequence);
      const std::uint32_t n =
          type.kind == TypeSpec::Kind::kArray ? type.bound : (type.bound == 1 ? 1 : 2);
      for (std::uint32_t i = 0; i < n; ++i) list.push_back(filled(registry, *type.element));
      return list;
    }
    case TypeSpec::Kind::kStruct: {
      YAML::Node map(YAML::NodeType::Map);
      for (const auto& f : registry.at(type.struct_name).fields) {
        map[f.name] = filled(registry, f.type);
      }
      return map;
    }
  }
  return {};
}

void idl_seeds(const fs::path& out) {
  for (const auto& [name, text] : hyfcq::idl::embedded_idl()) {
    write(out / "fuzz_idl_parser" / file_stem(name), text);
  }
  write(out / "fuzz_idl_parser/introspection_edge.idl", hyfcq::fuzz::read_file(HYFCQ_FUZZ_EDGE_IDL));
}

void cdr_seeds(const fs::path& out) {
  TypeRegistry registry;
  registry.add_idl_bundle(hyfcq::idl::embedded_idl());
  registry.add_idl(hyfcq::fuzz::read_file(HYFCQ_FUZZ_EDGE_IDL), "introspection_edge.idl");
  const auto names = registry.type_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto emit = [&](const char* kind, const std::vector<std::uint8_t>& payload) {
      std::string bytes(1, static_cast<char>(i));
      bytes += '\0';
      bytes.append(payload.begin(), payload.end());
      write(out / "fuzz_cdr_codec" / (file_stem(names[i]) + "_" + kind + ".cdr"), bytes);
    };
    emit("default", encode(registry, default_value(registry, names[i])));
    emit("filled", encode(registry, names[i], filled(registry, TypeSpec::make_struct(names[i]))));
  }
}

void yaml_seeds(const fs::path& out) {
  const fs::path source = HYFCQ_FUZZ_SOURCE_DIR;
  const auto copy_dir = [&](const fs::path& dir, const fs::path& target, const std::string& prefix) {
    for (const auto& entry : fs::directory_iterator(source / dir)) {
      if (entry.path().extension() != ".yaml") continue;
      const std::string name = file_stem((dir / entry.path().filename()).string());
      write(out / target / name, prefix + hyfcq::fuzz::read_file(entry.path()));
    }
  };
  copy_dir("config", "fuzz_yaml_params", "");
  copy_dir("config/systems", "fuzz_yaml_loaders", std::string(1, '\0'));  // system files
  copy_dir("deploy", "fuzz_yaml_loaders", std::string(1, '\1'));          // deployment files
}

/// A recording with two typed channels (schemas from the embedded IDL) and one without schema.
void write_recording(const fs::path& path, hyfcq::mcap::Compression compression, int messages,
                     std::uint64_t chunk_size_bytes) {
  fs::create_directories(path.parent_path());
  hyfcq::mcap::McapWriterOptions options;
  options.compression = compression;
  options.chunk_size_bytes = chunk_size_bytes;
  hyfcq::mcap::McapWriter writer(path.string(), options);
  const auto& idl = hyfcq::idl::embedded_idl();
  const std::uint16_t common = writer.add_schema("hyfcq_msgs::msg::Header", idl.at("hyfcq_msgs/common.idl"));
  const std::uint16_t a = writer.add_channel(common, "rt/header", {{"qos", "reliable"}});
  const std::uint16_t b = writer.add_channel(common, "rt/other");
  const std::uint16_t raw = writer.add_channel(0, "raw", {}, "");
  writer.write_metadata({"run", {{"scenario", "fuzz"}}});
  for (int i = 0; i < messages; ++i) {
    const std::uint8_t payload[12] = {0, 1, 0, 0, static_cast<std::uint8_t>(i), 0, 0, 0, 7, 0, 0, 0};
    const std::uint16_t channel = i % 3 == 0 ? a : (i % 3 == 1 ? b : raw);
    writer.write(channel, static_cast<std::uint32_t>(i), 1000000ULL * i, 1000000ULL * i + 5,
                 payload, sizeof payload);
  }
  writer.close();
}

void mcap_seeds(const fs::path& out, bool large) {
  const fs::path dir = out / "fuzz_mcap_reader";
  write_recording(dir / "zstd.mcap", hyfcq::mcap::Compression::kZstd, 12, 256);
  write_recording(dir / "plain.mcap", hyfcq::mcap::Compression::kNone, 9, 200);
  // Cut short inside the last chunk, like a recorder killed with SIGKILL.
  std::string plain = hyfcq::fuzz::read_file(dir / "plain.mcap");
  write(dir / "plain_cut.mcap", plain.substr(0, plain.size() * 2 / 3));
  if (large) write_recording(dir / "large.mcap", hyfcq::mcap::Compression::kZstd, 3000, 16 * 1024);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
    std::printf("usage: %s OUT_DIR [--large]\n", argv[0]);
    return argc < 2 ? 2 : 0;
  }
  const fs::path out = argv[1];
  const bool large = argc > 2 && std::strcmp(argv[2], "--large") == 0;
  idl_seeds(out);
  cdr_seeds(out);
  yaml_seeds(out);
  mcap_seeds(out, large);
  std::printf("seed corpora written to %s\n", out.c_str());
  return 0;
}
