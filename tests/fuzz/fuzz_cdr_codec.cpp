// Fuzz target: arbitrary bytes decoded as a CDR payload of one of the project's types (the
// embedded IDL of every message plus the introspection edge-case IDL).
//
// Input: byte 0 picks the type (modulo the number of types), byte 1 the decode options, the
// rest is the payload (encapsulation header included). Expected outcome for bad input:
// DecodeError. For a payload that decodes, the value must re-encode, and the re-encoded bytes
// must be a fixed point (decode + encode gives them back), and the YAML rendering must read
// back (from_yaml) to the same value. Anything else is a bug.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "embedded_idl.hpp"
#include "fuzz_support.hpp"
#include "hyfcq/introspection/introspection.hpp"

namespace {
using namespace hyfcq::introspection;

struct Types {
  TypeRegistry registry;
  std::vector<std::string> names;
};

const Types& types() {
  static const Types t = [] {
    Types out;
    out.registry.add_idl_bundle(hyfcq::idl::embedded_idl());
    out.registry.add_idl(hyfcq::fuzz::read_file(HYFCQ_FUZZ_EDGE_IDL), "introspection_edge.idl");
    out.names = out.registry.type_names();
    return out;
  }();
  return t;
}

std::string hex(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  for (std::uint8_t b : bytes) {
    s += kDigits[b >> 4];
    s += kDigits[b & 15];
  }
  return s;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  types();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const Types& t = types();
  const std::string& name = t.names[data[0] % t.names.size()];
  DecodeOptions options;
  options.allow_trailing_bytes = (data[1] & 1) != 0;
  options.max_depth = (data[1] & 2) != 0 ? 4 : 64;
  Value value;
  try {
    value = decode(t.registry, name, data + 2, size - 2, options);
  } catch (const DecodeError&) {
    return 0;
  }
  std::vector<std::uint8_t> bytes;
  try {
    bytes = encode(t.registry, value);
  } catch (const EncodeError& e) {
    hyfcq::fuzz::bug("decoded " + name + " does not re-encode: " + e.what());
  }
  try {
    const Value again = decode(t.registry, name, bytes);
    hyfcq::fuzz::expect(encode(t.registry, again) == bytes,
                        "re-encoded " + name + " is not a fixed point: " + hex(bytes));
  } catch (const DecodeError& e) {
    hyfcq::fuzz::bug("re-encoded " + name + " does not decode: " + e.what() + "\n" + hex(bytes));
  }
  const std::string yaml = to_yaml(value);
  try {
    // Text comparison: NaN payloads do not survive YAML (.nan), which is fine.
    const std::string again = to_yaml(from_yaml(t.registry, name, YAML::Load(yaml)));
    hyfcq::fuzz::expect(again == yaml, "YAML of " + name + " reads back to another value:\n" +
                                           yaml + "---\n" + again);
  } catch (const EncodeError& e) {
    hyfcq::fuzz::bug("YAML of " + name + " does not read back: " + e.what() + "\n" + yaml);
  } catch (const YAML::Exception& e) {
    hyfcq::fuzz::bug("YAML of " + name + " does not parse: " + e.what() + "\n" + yaml);
  }
  to_yaml(value, YamlOptions{3});
  return 0;
}
