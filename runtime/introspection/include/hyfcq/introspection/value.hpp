#pragma once
/// @file A dynamically typed sample: the tree that decode() returns and encode() consumes.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hyfcq/introspection/type_registry.hpp"

namespace hyfcq::introspection {

/// The bits of one primitive value. Which member is active follows the Primitive it belongs
/// to: bool, char and signed integers use `i`; octet and unsigned integers use `u`; float and
/// double use `d` (a float32 is stored widened to double).
union Scalar {
  std::int64_t i;
  std::uint64_t u;
  double d;
};

/// A decoded sample or a part of one.
///
/// Kinds: a primitive, a string, a struct (named fields in declaration order), a sequence or an
/// array. Lists whose elements are primitives are stored packed (8 bytes per element), so a
/// multi-megabyte sequence<octet> stays cheap; other lists hold child Values.
class Value {
 public:
  enum class Kind : std::uint8_t { kPrimitive, kString, kStruct, kSequence, kArray };

  /// An empty struct named "".
  Value() = default;

  /// @name Factories
  ///@{
  static Value boolean(bool v);
  /// A signed integer or char; `p` must satisfy is_signed_integer.
  static Value signed_integer(Primitive p, std::int64_t v);
  /// An unsigned integer or octet; `p` must satisfy is_unsigned_integer.
  static Value unsigned_integer(Primitive p, std::uint64_t v);
  /// A float or double; `p` must satisfy is_floating.
  static Value floating(Primitive p, double v);
  /// Any primitive from its raw bits.
  static Value primitive(Primitive p, Scalar bits);
  static Value string(std::string v);
  /// An empty struct of the given scoped type name; add fields with add_field.
  static Value structure(std::string type_name);
  /// An empty sequence (or array when `array` is true) of primitives (packed storage).
  static Value primitive_list(Primitive element, bool array);
  /// An empty sequence (or array) of non-primitive elements.
  static Value list(bool array);
  ///@}

  Kind kind() const noexcept { return kind_; }
  bool is_struct() const noexcept { return kind_ == Kind::kStruct; }
  bool is_list() const noexcept { return kind_ == Kind::kSequence || kind_ == Kind::kArray; }

  /// @name Primitives (a primitive Value; throws std::logic_error on other kinds)
  ///@{
  /// The primitive of a primitive Value, or the element primitive of a packed list.
  Primitive primitive() const;
  Scalar bits() const;
  bool as_bool() const;
  /// Signed view; throws std::range_error when an unsigned value does not fit.
  std::int64_t as_int64() const;
  /// Unsigned view; throws std::range_error for negative values.
  std::uint64_t as_uint64() const;
  /// Any numeric primitive converted to double.
  double as_double() const;
  ///@}

  /// The text of a string Value (throws std::logic_error on other kinds).
  const std::string& as_string() const;

  /// @name Structs
  ///@{
  /// Scoped type name of a struct Value.
  const std::string& type_name() const;
  std::size_t field_count() const;
  const std::string& field_name(std::size_t index) const;
  const Value& field(std::size_t index) const;
  Value& field(std::size_t index);
  /// The field called `name`, or nullptr.
  const Value* find(std::string_view name) const;
  /// The field called `name`; throws std::out_of_range listing the field names.
  const Value& operator[](std::string_view name) const;
  /// Appends a field and returns it.
  Value& add_field(std::string name, Value v);
  ///@}

  /// @name Lists
  ///@{
  /// True for a list stored packed (primitive elements).
  bool packed() const noexcept { return is_list() && packed_; }
  /// Number of elements of a list.
  std::size_t size() const;
  /// Element `index` (a copy; primitives are materialized from packed storage).
  Value at(std::size_t index) const;
  /// Child elements of a non-packed list.
  const std::vector<Value>& elements() const;
  std::vector<Value>& elements();
  /// Raw elements of a packed list.
  const std::vector<Scalar>& scalars() const;
  std::vector<Scalar>& scalars();
  /// Appends to a non-packed list.
  void push_back(Value v);
  /// Appends to a packed list.
  void push_back(Scalar bits);
  ///@}

 private:
  void expect(Kind k, const char* what) const;

  Kind kind_{Kind::kStruct};
  Primitive primitive_{Primitive::kOctet};
  bool packed_{false};
  Scalar scalar_{};
  std::string text_;                ///< string value, or struct type name
  std::vector<std::string> names_;  ///< struct field names
  std::vector<Value> children_;     ///< struct fields / non-packed list elements
  std::vector<Scalar> scalars_;     ///< packed list elements
};

}  // namespace hyfcq::introspection
