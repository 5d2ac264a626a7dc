#pragma once
/// @file Schema-driven CDR codec for the types of a TypeRegistry (no Fast DDS headers).
///
/// Wire format (what Fast DDS 2.9 / Fast-CDR 1.0 write for final structs, DDS_CDR mode):
/// a 4-byte encapsulation header (0x00 0x01 = CDR_LE, 0x00 0x00 = CDR_BE, then two option
/// bytes), then the members in declaration order. Alignment is relative to the first byte after
/// the header: a primitive of size n is aligned to n (8 for 64-bit types). bool is one byte
/// (0 or 1); string = uint32 length including the NUL, the bytes, the NUL; sequence = uint32
/// count then the elements; array = the elements. decode() also reads XCDR2 final types
/// (0x00 0x06 / 0x00 0x07): 64-bit types aligned to 4, and a DHEADER (uint32 byte size) before
/// sequences and arrays of non-primitive elements. encode() always writes XCDR1 LE.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hyfcq/introspection/type_registry.hpp"
#include "hyfcq/introspection/value.hpp"
#include "hyfcq/introspection/yaml_format.hpp"  // to_yaml / describe come with the codec

namespace YAML {
class Node;
}

namespace hyfcq::introspection {

/// Encapsulation identifiers (first two header bytes, big endian).
constexpr std::uint16_t kEncapsulationCdrBe = 0x0000;
constexpr std::uint16_t kEncapsulationCdrLe = 0x0001;
constexpr std::uint16_t kEncapsulationCdr2Be = 0x0006;
constexpr std::uint16_t kEncapsulationCdr2Le = 0x0007;
/// Size of the encapsulation header.
constexpr std::size_t kEncapsulationHeaderSize = 4;

/// A payload that does not match the type: truncated, malformed or with trailing data.
/// what() names the field path and byte offset, e.g.
/// "payload truncated at Odometry.position_m.y (offset 52, payload size 52)".
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Input that cannot be encoded as the type: unknown field, wrong type, out-of-range value.
/// what() names the field path, e.g. "Odometry.position_m.x: expected a number, got 'abc'".
class EncodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Limits applied while decoding untrusted payloads.
struct DecodeOptions {
  /// Maximum nesting of structs/sequences/arrays.
  std::size_t max_depth{64};
  /// Accept bytes after the last member. When false, up to 3 bytes (alignment padding some
  /// writers add) are still accepted; more is an error.
  bool allow_trailing_bytes{false};
};

/// Decodes a serialized payload (encapsulation header included) of type `type_name` (scoped
/// or DDS name). Every read is bounds-checked; sequence counts that cannot fit in the
/// remaining bytes are rejected before any allocation.
/// @throws UnknownTypeError for an unknown type; DecodeError for a bad payload.
Value decode(const TypeRegistry& registry, std::string_view type_name, const std::uint8_t* data,
             std::size_t size, const DecodeOptions& options = {});

/// decode() for a byte vector.
Value decode(const TypeRegistry& registry, std::string_view type_name,
             const std::vector<std::uint8_t>& payload, const DecodeOptions& options = {});

/// A struct Value of `type_name` with every field at its default: 0, false, "", empty
/// sequences, arrays of defaults.
Value default_value(const TypeRegistry& registry, std::string_view type_name);

/// Builds a validated Value of `type_name` from YAML (a map of field names, nested maps for
/// structs, YAML lists for sequences and arrays). Missing fields take their defaults; a null
/// node means "all defaults". Floats accept .nan/.inf/-.inf; integers decimal or 0x hex.
/// @throws EncodeError naming the field path: unknown field (with the list of valid names),
///         wrong node kind, unparsable or out-of-range number, wrong array length, sequence or
///         string longer than its bound.
Value from_yaml(const TypeRegistry& registry, std::string_view type_name, const YAML::Node& fields);

/// Serializes a struct Value as XCDR1 little endian with the 4-byte header, the way Fast DDS
/// 2.9 does. The Value must have the shape of its type (as produced by decode, default_value
/// or from_yaml); otherwise EncodeError names the mismatching field.
std::vector<std::uint8_t> encode(const TypeRegistry& registry, const Value& sample);

/// from_yaml + encode.
std::vector<std::uint8_t> encode(const TypeRegistry& registry, std::string_view type_name,
                                 const YAML::Node& fields);

}  // namespace hyfcq::introspection
