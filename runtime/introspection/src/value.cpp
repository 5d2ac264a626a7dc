#include "hyfcq/introspection/value.hpp"

#include <limits>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "value_kind.hpp"

namespace hyfcq::introspection {

const char* detail::value_kind_name(Value::Kind kind) {
  switch (kind) {
    case Value::Kind::kPrimitive:
      return "primitive";
    case Value::Kind::kString:
      return "string";
    case Value::Kind::kStruct:
      return "struct";
    case Value::Kind::kSequence:
      return "sequence";
    case Value::Kind::kArray:
      return "array";
  }
  return "?";
}

std::string detail::kind_with_article(Value::Kind kind) {
  const std::string name = value_kind_name(kind);
  if (name == "?") return name;
  const bool starts_with_vowel = std::string_view("aeiou").find(name.front()) != std::string::npos;
  return (starts_with_vowel ? "an " : "a ") + name;
}

namespace {
using detail::value_kind_name;
}  // namespace

Value Value::boolean(bool v) {
  Scalar s{};
  s.i = v ? 1 : 0;
  return primitive(Primitive::kBool, s);
}

Value Value::signed_integer(Primitive p, std::int64_t v) {
  if (!is_signed_integer(p)) throw std::logic_error("Value::signed_integer: not a signed type");
  Scalar s{};
  s.i = v;
  return primitive(p, s);
}

Value Value::unsigned_integer(Primitive p, std::uint64_t v) {
  if (!is_unsigned_integer(p)) {
    throw std::logic_error("Value::unsigned_integer: not an unsigned type");
  }
  Scalar s{};
  s.u = v;
  return primitive(p, s);
}

Value Value::floating(Primitive p, double v) {
  if (!is_floating(p)) throw std::logic_error("Value::floating: not a floating type");
  Scalar s{};
  s.d = v;
  return primitive(p, s);
}

Value Value::primitive(Primitive p, Scalar bits) {
  Value v;
  v.kind_ = Kind::kPrimitive;
  v.primitive_ = p;
  v.scalar_ = bits;
  return v;
}

Value Value::string(std::string text) {
  Value v;
  v.kind_ = Kind::kString;
  v.text_ = std::move(text);
  return v;
}

Value Value::structure(std::string type_name) {
  Value v;
  v.kind_ = Kind::kStruct;
  v.text_ = std::move(type_name);
  return v;
}

Value Value::primitive_list(Primitive element, bool array) {
  Value v;
  v.kind_ = array ? Kind::kArray : Kind::kSequence;
  v.primitive_ = element;
  v.packed_ = true;
  return v;
}

Value Value::list(bool array) {
  Value v;
  v.kind_ = array ? Kind::kArray : Kind::kSequence;
  v.packed_ = false;
  return v;
}

void Value::expect(Kind k, const char* what) const {
  if (kind_ != k) {
    throw std::logic_error(std::string("Value::") + what + " on a " + value_kind_name(kind_) +
                           " value (expected " + value_kind_name(k) + ")");
  }
}

Primitive Value::primitive() const {
  if (kind_ != Kind::kPrimitive && !packed()) {
    throw std::logic_error(std::string("Value::primitive on a ") + value_kind_name(kind_) +
                           " value");
  }
  return primitive_;
}

Scalar Value::bits() const {
  expect(Kind::kPrimitive, "bits");
  return scalar_;
}

bool Value::as_bool() const {
  expect(Kind::kPrimitive, "as_bool");
  if (is_floating(primitive_)) return scalar_.d != 0.0;
  return scalar_.u != 0;
}

std::int64_t Value::as_int64() const {
  expect(Kind::kPrimitive, "as_int64");
  if (is_floating(primitive_)) return static_cast<std::int64_t>(scalar_.d);
  if (is_unsigned_integer(primitive_)) {
    if (scalar_.u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      throw std::range_error("Value::as_int64: value does not fit in int64");
    }
    return static_cast<std::int64_t>(scalar_.u);
  }
  return scalar_.i;
}

std::uint64_t Value::as_uint64() const {
  expect(Kind::kPrimitive, "as_uint64");
  if (is_floating(primitive_)) return static_cast<std::uint64_t>(scalar_.d);
  if (is_unsigned_integer(primitive_)) return scalar_.u;
  if (scalar_.i < 0) throw std::range_error("Value::as_uint64: negative value");
  return static_cast<std::uint64_t>(scalar_.i);
}

double Value::as_double() const {
  expect(Kind::kPrimitive, "as_double");
  if (is_floating(primitive_)) return scalar_.d;
  if (is_unsigned_integer(primitive_)) return static_cast<double>(scalar_.u);
  return static_cast<double>(scalar_.i);
}

const std::string& Value::as_string() const {
  expect(Kind::kString, "as_string");
  return text_;
}

const std::string& Value::type_name() const {
  expect(Kind::kStruct, "type_name");
  return text_;
}

std::size_t Value::field_count() const {
  expect(Kind::kStruct, "field_count");
  return children_.size();
}

const std::string& Value::field_name(std::size_t index) const {
  expect(Kind::kStruct, "field_name");
  return names_.at(index);
}

const Value& Value::field(std::size_t index) const {
  expect(Kind::kStruct, "field");
  return children_.at(index);
}

Value& Value::field(std::size_t index) {
  expect(Kind::kStruct, "field");
  return children_.at(index);
}

const Value* Value::find(std::string_view name) const {
  expect(Kind::kStruct, "find");
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return &children_[i];
  }
  return nullptr;
}

const Value& Value::operator[](std::string_view name) const {
  if (const Value* v = find(name)) return *v;
  std::string names;
  for (const auto& n : names_) names += (names.empty() ? "" : ", ") + n;
  throw std::out_of_range("no field '" + std::string(name) + "' in " + text_ +
                          " (fields: " + names + ")");
}

Value& Value::add_field(std::string name, Value v) {
  expect(Kind::kStruct, "add_field");
  names_.push_back(std::move(name));
  children_.push_back(std::move(v));
  return children_.back();
}

std::size_t Value::size() const {
  if (!is_list()) {
    throw std::logic_error(std::string("Value::size on a ") + value_kind_name(kind_) + " value");
  }
  return packed_ ? scalars_.size() : children_.size();
}

Value Value::at(std::size_t index) const {
  if (!is_list()) {
    throw std::logic_error(std::string("Value::at on a ") + value_kind_name(kind_) + " value");
  }
  if (packed_) return primitive(primitive_, scalars_.at(index));
  return children_.at(index);
}

const std::vector<Value>& Value::elements() const {
  if (!is_list() || packed_) throw std::logic_error("Value::elements on a non-list or packed list");
  return children_;
}

std::vector<Value>& Value::elements() {
  if (!is_list() || packed_) throw std::logic_error("Value::elements on a non-list or packed list");
  return children_;
}

const std::vector<Scalar>& Value::scalars() const {
  if (!packed()) throw std::logic_error("Value::scalars on a value that is not a packed list");
  return scalars_;
}

std::vector<Scalar>& Value::scalars() {
  if (!packed()) throw std::logic_error("Value::scalars on a value that is not a packed list");
  return scalars_;
}

void Value::push_back(Value v) { elements().push_back(std::move(v)); }

void Value::push_back(Scalar bits) { scalars().push_back(bits); }

}  // namespace hyfcq::introspection
