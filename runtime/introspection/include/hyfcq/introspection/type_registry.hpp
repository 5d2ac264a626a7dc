#pragma once
/// @file Schema model of the IDL subset the project uses, and a registry built from IDL text.
///
/// Supported IDL: `//` and `/* */` comments, preprocessor lines (ignored), nested modules,
/// structs (and forward declarations), typedefs, integer constants (usable as bounds), the
/// primitive types (boolean, octet, char, int8..uint64 and the short/long/long long spellings,
/// float, double), string and string<N>, sequence<T> and sequence<T, N>, fixed arrays
/// `T name[N][M]`, and scoped or unscoped references to other structs and typedefs (resolved
/// in the enclosing modules first, innermost outwards). Annotations are skipped, except
/// @mutable and @optional, which change the wire format and are rejected.

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hyfcq::introspection {

/// Primitive (fixed-size) IDL types.
enum class Primitive : std::uint8_t {
  kBool,
  kOctet,
  kChar,
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kInt64,
  kUint64,
  kFloat32,
  kFloat64,
};

/// Size in bytes of a primitive in CDR (also its alignment in XCDR1).
constexpr std::size_t primitive_size(Primitive p) {
  switch (p) {
    case Primitive::kBool:
    case Primitive::kOctet:
    case Primitive::kChar:
    case Primitive::kInt8:
    case Primitive::kUint8:
      return 1;
    case Primitive::kInt16:
    case Primitive::kUint16:
      return 2;
    case Primitive::kInt32:
    case Primitive::kUint32:
    case Primitive::kFloat32:
      return 4;
    case Primitive::kInt64:
    case Primitive::kUint64:
    case Primitive::kFloat64:
      return 8;
  }
  return 1;
}

/// True for int8..int64 and char (stored as signed integers in a Value).
constexpr bool is_signed_integer(Primitive p) {
  return p == Primitive::kInt8 || p == Primitive::kInt16 || p == Primitive::kInt32 ||
         p == Primitive::kInt64 || p == Primitive::kChar;
}

/// True for octet and uint8..uint64.
constexpr bool is_unsigned_integer(Primitive p) {
  return p == Primitive::kOctet || p == Primitive::kUint8 || p == Primitive::kUint16 ||
         p == Primitive::kUint32 || p == Primitive::kUint64;
}

/// True for float and double.
constexpr bool is_floating(Primitive p) {
  return p == Primitive::kFloat32 || p == Primitive::kFloat64;
}

/// IDL 4 spelling of a primitive ("uint32", "double", "boolean", ...).
std::string_view primitive_name(Primitive p);

/// The type of a struct member, a sequence element or an array element.
struct TypeSpec {
  enum class Kind : std::uint8_t { kPrimitive, kString, kStruct, kSequence, kArray };

  Kind kind{Kind::kPrimitive};
  Primitive primitive{Primitive::kOctet};   ///< kPrimitive only
  std::string struct_name;                  ///< kStruct only: fully scoped, e.g. "a::msg::T"
  std::shared_ptr<const TypeSpec> element;  ///< kSequence / kArray: the (immutable) element type
  std::uint32_t bound{0};  ///< kString/kSequence: max length (0 = unbounded); kArray: length

  /// IDL-like spelling: "double", "string<8>", "sequence<a::msg::V>", "float[3]".
  std::string to_string() const;

  static TypeSpec make_primitive(Primitive p);
  static TypeSpec make_string(std::uint32_t bound = 0);
  static TypeSpec make_struct(std::string scoped_name);
  static TypeSpec make_sequence(TypeSpec element, std::uint32_t bound = 0);
  static TypeSpec make_array(TypeSpec element, std::uint32_t length);
};

/// Structural equality (element types compared by value).
bool operator==(const TypeSpec& a, const TypeSpec& b);
inline bool operator!=(const TypeSpec& a, const TypeSpec& b) { return !(a == b); }

/// A struct member.
struct Field {
  std::string name;
  TypeSpec type;
  std::string comment;  ///< trailing `//` comment on the member's line, trimmed (may be empty)
  int line{0};          ///< line of the member in its IDL text
};

/// A struct definition.
struct StructDef {
  std::string name;  ///< fully scoped, e.g. "hyfcq_msgs::msg::Odometry"
  std::vector<Field> fields;
  std::string source;  ///< name of the IDL text it came from
  int line{0};

  /// The member called `field_name`, or nullptr.
  const Field* find_field(std::string_view field_name) const;
  /// Last component of the scoped name ("Odometry").
  std::string short_name() const;
};

/// Syntax or semantic error in IDL text; what() is "source:line:column: message".
class IdlError : public std::runtime_error {
 public:
  IdlError(const std::string& source, int line, int column, const std::string& message);
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  int line_;
  int column_;
};

/// A type name that the registry does not know.
class UnknownTypeError : public std::out_of_range {
 public:
  using std::out_of_range::out_of_range;
};

/// `a::msg::T` -> `a::msg::dds_::T_` (the fastddsgen -typeros2 / ROS 2 DDS type name).
std::string to_dds_type_name(std::string_view scoped_name);
/// Inverse of to_dds_type_name; nullopt when `dds_name` is not of that form.
std::optional<std::string> from_dds_type_name(std::string_view dds_name);

/// All struct types parsed from one or more IDL texts.
///
/// Adding the same definition again (same scoped name, same members and types) is a no-op,
/// so self-contained files that each inline common.idl can all be added. A different
/// definition under a known name is an error. add_idl is atomic: on error nothing is added.
class TypeRegistry {
 public:
  TypeRegistry() = default;

  /// Parses `text` and adds its structs, typedefs and constants.
  /// @param source name used in error messages (e.g. "hyfcq_msgs/state.idl").
  /// @throws IdlError on a syntax error, unsupported construct, unresolved type reference or a
  ///         conflicting redefinition.
  void add_idl(std::string_view text, const std::string& source = "<idl>");

  /// add_idl for every entry (name -> text), e.g. hyfcq::idl::embedded_idl().
  void add_idl_bundle(const std::map<std::string, std::string>& files);

  /// Looks up a struct by scoped name ("a::msg::T", optional leading "::") or by its DDS type
  /// name ("a::msg::dds_::T_"). nullptr when unknown.
  const StructDef* find(std::string_view name) const noexcept;

  /// Like find, but throws UnknownTypeError (listing types with the same short name, if any).
  const StructDef& at(std::string_view name) const;

  bool contains(std::string_view name) const noexcept { return find(name) != nullptr; }

  /// Scoped names of all structs, sorted.
  std::vector<std::string> type_names() const;

  std::size_t size() const noexcept { return structs_.size(); }

  /// Typedef by scoped name (nullptr when unknown).
  const TypeSpec* find_typedef(std::string_view scoped_name) const noexcept;

  /// Integer constant by scoped name (nullopt when unknown).
  std::optional<std::int64_t> find_constant(std::string_view scoped_name) const noexcept;

 private:
  std::map<std::string, StructDef, std::less<>> structs_;
  std::map<std::string, TypeSpec, std::less<>> typedefs_;
  std::map<std::string, std::int64_t, std::less<>> constants_;
};

}  // namespace hyfcq::introspection
