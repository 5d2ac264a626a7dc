// Fuzz target: arbitrary text through the IDL parser (TypeRegistry::add_idl).
//
// Expected outcome for bad input: IdlError. For text that parses, every struct must be usable:
// found under its scoped and DDS names, its default value encodes, decodes back to the same
// bytes and its YAML rendering reads back to the same value; describe() and field_paths() work.
// Anything else (another exception, a sanitizer report, a crash) is a bug.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "hyfcq/introspection/introspection.hpp"

namespace {
using namespace hyfcq::introspection;

// Types with more primitive elements than this are not instantiated (a 2^32-element array
// parses fine but its default value needs 32 GiB).
constexpr double kMaxInstantiatedElements = 1e5;

/// Number of primitive/string elements of a default value (sequences are empty).
double element_count(const TypeRegistry& registry, const TypeSpec& type, int depth) {
  hyfcq::fuzz::expect(depth < 1000, "struct nesting does not end (recursive type accepted)");
  switch (type.kind) {
    case TypeSpec::Kind::kPrimitive:
    case TypeSpec::Kind::kString:
    case TypeSpec::Kind::kSequence:
      return 1;
    case TypeSpec::Kind::kArray:
      return type.bound * element_count(registry, *type.element, depth + 1);
    case TypeSpec::Kind::kStruct: {
      double n = 1;
      for (const auto& f : registry.at(type.struct_name).fields) {
        n += element_count(registry, f.type, depth + 1);
        if (n > kMaxInstantiatedElements) break;
      }
      return n;
    }
  }
  return 1;
}

void check_type(const TypeRegistry& registry, const std::string& name) {
  const StructDef& def = registry.at(name);
  hyfcq::fuzz::expect(&registry.at(def.name) == &def, "struct not found by its name: " + name);
  hyfcq::fuzz::expect(registry.find(to_dds_type_name(name)) != nullptr,
                      "struct not found under its DDS type name: " + name);
  field_paths(registry, name);
  describe(registry, name);
  if (element_count(registry, TypeSpec::make_struct(name), 0) > kMaxInstantiatedElements) return;

  const Value sample = default_value(registry, name);
  const std::vector<std::uint8_t> bytes = encode(registry, sample);
  const Value decoded = decode(registry, name, bytes);
  hyfcq::fuzz::expect(encode(registry, decoded) == bytes,
                      "default value of " + name + " does not survive encode/decode");
  const std::string yaml = to_yaml(sample);
  hyfcq::fuzz::expect(encode(registry, name, YAML::Load(yaml)) == bytes,
                      "default value of " + name + " does not survive to_yaml/from_yaml:\n" + yaml);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  TypeRegistry registry;
  try {
    registry.add_idl(text, "fuzz.idl");
  } catch (const IdlError&) {
    hyfcq::fuzz::expect(registry.size() == 0, "add_idl failed but added types");
    return 0;
  }
  for (const auto& name : registry.type_names()) check_type(registry, name);
  // Adding the same text again is a no-op (identical definitions).
  const std::size_t types = registry.size();
  try {
    registry.add_idl(text, "fuzz.idl");
  } catch (const IdlError& e) {
    hyfcq::fuzz::bug(std::string("re-adding accepted IDL failed: ") + e.what());
  }
  hyfcq::fuzz::expect(registry.size() == types, "re-adding IDL changed the registry");
  return 0;
}
