#include "hyfcq/introspection/cdr_codec.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>

#include "value_kind.hpp"

namespace hyfcq::introspection {
namespace {

using detail::kind_with_article;

constexpr bool kHostLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
/// Maximum alignment of XCDR1 (64-bit types) and XCDR2 (64-bit types aligned to 4).
constexpr std::size_t kMaxAlignXcdr1 = 8;
constexpr std::size_t kMaxAlignXcdr2 = 4;
/// Count cap for sequences whose elements can take zero bytes (empty structs).
constexpr std::uint64_t kMaxZeroSizeElements = 1u << 16;

// ---- field paths -------------------------------------------------------------------------

/// The path of the field being processed, formatted only when an error is reported:
/// "Odometry.position_m.y", "Trajectory.control_points_m[3].x".
class FieldPath {
 public:
  explicit FieldPath(std::string root) : root_(std::move(root)) {}

  void push(const std::string& name) { parts_.push_back(Part{&name, 0}); }
  void push(std::size_t index) { parts_.push_back(Part{nullptr, index}); }
  void pop() { parts_.pop_back(); }

  std::string str() const {
    std::string out = root_;
    for (const auto& p : parts_) {
      if (p.name != nullptr) {
        out += "." + *p.name;
      } else {
        out += "[" + std::to_string(p.index) + "]";
      }
    }
    return out;
  }

 private:
  struct Part {
    const std::string* name;
    std::size_t index;
  };
  std::string root_;
  std::vector<Part> parts_;
};

/// RAII push/pop of one path component.
class PathScope {
 public:
  PathScope(FieldPath& path, const std::string& name) : path_(path) { path_.push(name); }
  PathScope(FieldPath& path, std::size_t index) : path_(path) { path_.push(index); }
  ~PathScope() { path_.pop(); }
  PathScope(const PathScope&) = delete;
  PathScope& operator=(const PathScope&) = delete;

 private:
  FieldPath& path_;
};

/// The two's-complement value of the low `size_bytes` bytes of `raw` (1, 2, 4 or 8), as a
/// static_cast to the signed integer of that width gives it.
std::int64_t sign_extended(std::uint64_t raw, std::size_t size_bytes) {
  if (size_bytes >= 8) return static_cast<std::int64_t>(raw);
  const std::uint64_t sign_bit = std::uint64_t{1} << (8 * size_bytes - 1);
  const std::uint64_t low_bytes = raw & ((sign_bit << 1) - 1);
  return static_cast<std::int64_t>((low_bytes ^ sign_bit) - sign_bit);
}

/// Converts raw little/big-endian-corrected bits of `size` bytes to a Scalar.
Scalar scalar_from_bits(Primitive p, std::uint64_t raw) {
  Scalar s{};
  switch (p) {
    case Primitive::kBool:
      s.i = raw != 0 ? 1 : 0;
      break;
    case Primitive::kChar:
    case Primitive::kInt8:
    case Primitive::kInt16:
    case Primitive::kInt32:
    case Primitive::kInt64:
      s.i = sign_extended(raw, primitive_size(p));
      break;
    case Primitive::kOctet:
    case Primitive::kUint8:
    case Primitive::kUint16:
    case Primitive::kUint32:
    case Primitive::kUint64:
      s.u = raw;
      break;
    case Primitive::kFloat32: {
      const auto bits = static_cast<std::uint32_t>(raw);
      float f;
      std::memcpy(&f, &bits, sizeof f);
      s.d = f;
      break;
    }
    case Primitive::kFloat64: {
      double d;
      std::memcpy(&d, &raw, sizeof d);
      s.d = d;
      break;
    }
  }
  return s;
}

/// The inverse of scalar_from_bits (truncating integers to the primitive's width).
std::uint64_t bits_from_scalar(Primitive p, Scalar s) {
  switch (p) {
    case Primitive::kFloat32: {
      const float f = static_cast<float>(s.d);
      std::uint32_t bits;
      std::memcpy(&bits, &f, sizeof bits);
      return bits;
    }
    case Primitive::kFloat64: {
      std::uint64_t bits;
      std::memcpy(&bits, &s.d, sizeof bits);
      return bits;
    }
    case Primitive::kBool:
      return s.i != 0 ? 1 : 0;
    default:
      return s.u;  // two's complement: the low bytes are the value for signed types too
  }
}

/// Minimum serialized size of a type (no alignment), used to reject absurd sequence counts.
class MinSizes {
 public:
  /// Saturation value (larger than any payload).
  static constexpr std::uint64_t kMinSizeCap = std::uint64_t{1} << 40;

  explicit MinSizes(const TypeRegistry& registry) : registry_(registry) {}

  std::uint64_t of(const TypeSpec& t) {
    switch (t.kind) {
      case TypeSpec::Kind::kPrimitive:
        return primitive_size(t.primitive);
      case TypeSpec::Kind::kString:
      case TypeSpec::Kind::kSequence:
        return 4;
      case TypeSpec::Kind::kArray: {
        const std::uint64_t element = of(*t.element);
        if (element != 0 && t.bound > kMinSizeCap / element) return kMinSizeCap;
        return element * t.bound;
      }
      case TypeSpec::Kind::kStruct: {
        auto it = cache_.find(t.struct_name);
        if (it != cache_.end()) return it->second;
        std::uint64_t total = 0;
        for (const auto& f : registry_.at(t.struct_name).fields) total += of(f.type);
        total = std::min(total, kMinSizeCap);
        cache_[t.struct_name] = total;
        return total;
      }
    }
    return 1;
  }

 private:
  const TypeRegistry& registry_;
  std::map<std::string, std::uint64_t> cache_;
};

// ---- decoding ----------------------------------------------------------------------------

class Decoder {
 public:
  Decoder(const TypeRegistry& registry, const StructDef& root, const std::uint8_t* data,
          std::size_t size, const DecodeOptions& options)
      : registry_(registry),
        root_(root),
        payload_(data),
        payload_size_(size),
        options_(options),
        path_(root.short_name()),
        min_sizes_(registry) {}

  Value run() {
    if (payload_ == nullptr && payload_size_ != 0) {
      throw DecodeError("decoding " + root_.name + ": null payload pointer");
    }
    if (payload_size_ < kEncapsulationHeaderSize) {
      throw DecodeError("payload of " + std::to_string(payload_size_) + " bytes is shorter " +
                        "than the 4-byte encapsulation header (type " + root_.name + ")");
    }
    const std::uint16_t id = static_cast<std::uint16_t>((payload_[0] << 8) | payload_[1]);
    switch (id) {
      case kEncapsulationCdrLe:
        swap_ = !kHostLittleEndian;
        max_align_ = kMaxAlignXcdr1;
        break;
      case kEncapsulationCdrBe:
        swap_ = kHostLittleEndian;
        max_align_ = kMaxAlignXcdr1;
        break;
      case kEncapsulationCdr2Le:
        swap_ = !kHostLittleEndian;
        max_align_ = kMaxAlignXcdr2;
        xcdr2_ = true;
        break;
      case kEncapsulationCdr2Be:
        swap_ = kHostLittleEndian;
        max_align_ = kMaxAlignXcdr2;
        xcdr2_ = true;
        break;
      default: {
        char buf[8];
        std::snprintf(buf, sizeof buf, "0x%04x", id);
        throw DecodeError(std::string("unsupported encapsulation ") + buf + " decoding " +
                          root_.name + " (supported: CDR_LE 0x0001, CDR_BE 0x0000, " +
                          "CDR2_LE 0x0007, CDR2_BE 0x0006 for final types)");
      }
    }
    data_ = payload_ + kEncapsulationHeaderSize;
    size_ = payload_size_ - kEncapsulationHeaderSize;
    Value v = read_struct(root_, 0);
    const std::size_t trailing = size_ - pos_;
    constexpr std::size_t kMaxPadding = 3;
    if (trailing > kMaxPadding && !options_.allow_trailing_bytes) {
      throw DecodeError(std::to_string(trailing) + " unexpected bytes after the end of " +
                        root_.name + " (offset " + std::to_string(offset()) + ", payload size " +
                        std::to_string(payload_size_) + "): wrong type?");
    }
    return v;
  }

 private:
  std::size_t offset() const { return pos_ + kEncapsulationHeaderSize; }

  [[noreturn]] void truncated() const {
    throw DecodeError("payload truncated at " + path_.str() + " (offset " +
                      std::to_string(offset()) + ", payload size " + std::to_string(payload_size_) +
                      ")");
  }

  [[noreturn]] void malformed(const std::string& what) const {
    throw DecodeError("malformed payload at " + path_.str() + " (offset " +
                      std::to_string(offset()) + "): " + what);
  }

  void align(std::size_t n) {
    const std::size_t a = std::min(n, max_align_);
    const std::size_t pad = (a - pos_ % a) % a;
    if (pad > size_ - pos_) truncated();
    pos_ += pad;
  }

  void need(std::size_t n) const {
    if (n > size_ - pos_) truncated();
  }

  std::uint64_t read_raw(std::size_t n) {
    need(n);
    std::uint8_t bytes[8] = {};
    std::memcpy(bytes, data_ + pos_, n);
    if (swap_) std::reverse(bytes, bytes + n);
    std::uint64_t raw = 0;
    if (kHostLittleEndian) {
      std::memcpy(&raw, bytes, n);
    } else {
      std::memcpy(reinterpret_cast<std::uint8_t*>(&raw) + (8 - n), bytes, n);
    }
    pos_ += n;
    return raw;
  }

  Scalar read_primitive(Primitive p, bool aligned) {
    const std::size_t n = primitive_size(p);
    if (!aligned) align(n);
    const std::uint64_t raw = read_raw(n);
    if (p == Primitive::kBool && raw > 1) {
      pos_ -= n;
      malformed("invalid boolean value " + std::to_string(raw));
    }
    return scalar_from_bits(p, raw);
  }

  std::uint32_t read_count() {
    align(4);
    return static_cast<std::uint32_t>(read_raw(4));
  }

  void check_depth(std::size_t depth) const {
    if (depth > options_.max_depth) {
      malformed("nesting deeper than " + std::to_string(options_.max_depth));
    }
  }

  Value read_struct(const StructDef& def, std::size_t depth) {
    check_depth(depth);
    Value v = Value::structure(def.name);
    for (const auto& f : def.fields) {
      PathScope scope(path_, f.name);
      v.add_field(f.name, read(f.type, depth));
    }
    return v;
  }

  Value read(const TypeSpec& t, std::size_t depth) {
    switch (t.kind) {
      case TypeSpec::Kind::kPrimitive:
        return Value::primitive(t.primitive, read_primitive(t.primitive, false));
      case TypeSpec::Kind::kString:
        return Value::string(read_string(t.bound));
      case TypeSpec::Kind::kStruct:
        return read_struct(registry_.at(t.struct_name), depth + 1);
      case TypeSpec::Kind::kSequence:
      case TypeSpec::Kind::kArray: {
        // XCDR2 puts a DHEADER (byte size) before collections of non-primitive elements
        // (multi-dimensional arrays of primitives excepted).
        const bool dheader = xcdr2_ && needs_dheader(t);
        std::size_t end = 0;
        if (dheader) {
          const std::uint32_t bytes = read_count();
          if (bytes > size_ - pos_) {
            pos_ -= 4;
            truncated();
          }
          end = pos_ + bytes;
        }
        Value list;
        if (t.kind == TypeSpec::Kind::kSequence) {
          const std::uint32_t count = read_count();
          if (t.bound != 0 && count > t.bound) {
            pos_ -= 4;
            malformed("sequence length " + std::to_string(count) + " exceeds its bound " +
                      std::to_string(t.bound));
          }
          list = read_elements(*t.element, count, /*array=*/false, depth);
        } else {
          list = read_elements(*t.element, t.bound, /*array=*/true, depth);
        }
        if (dheader && pos_ != end) {
          malformed("collection size " + std::to_string(pos_) + " differs from its DHEADER " +
                    std::to_string(end));
        }
        return list;
      }
    }
    malformed("unknown type kind");
  }

  static bool needs_dheader(const TypeSpec& t) {
    const TypeSpec* inner = t.element.get();
    if (t.kind == TypeSpec::Kind::kArray) {
      while (inner->kind == TypeSpec::Kind::kArray) inner = inner->element.get();
    }
    return inner->kind != TypeSpec::Kind::kPrimitive;
  }

  std::string read_string(std::uint32_t bound) {
    const std::uint32_t length = read_count();
    if (length == 0) return std::string();  // Fast-CDR accepts a zero length as ""
    if (length > size_ - pos_) {
      pos_ -= 4;
      if (length > payload_size_) {
        malformed("string length " + std::to_string(length) + " exceeds the payload size");
      }
      truncated();
    }
    if (data_[pos_ + length - 1] != 0) {
      pos_ -= 4;
      malformed("string of length " + std::to_string(length) + " is not NUL-terminated");
    }
    if (bound != 0 && length - 1 > bound) {
      pos_ -= 4;
      malformed("string length " + std::to_string(length - 1) + " exceeds its bound " +
                std::to_string(bound));
    }
    if (const void* nul = std::memchr(data_ + pos_, 0, length - 1)) {
      const auto at = static_cast<const std::uint8_t*>(nul) - (data_ + pos_);
      pos_ -= 4;
      malformed("string contains a NUL character at index " + std::to_string(at));
    }
    std::string s(reinterpret_cast<const char*>(data_ + pos_), length - 1);
    pos_ += length;
    return s;
  }

  Value read_elements(const TypeSpec& element, std::uint32_t count, bool array, std::size_t depth) {
    check_depth(depth + 1);
    // A count whose elements could not fit in the whole payload is corrupt; one that merely
    // exceeds the remaining bytes is a truncation, reported by the element read that fails.
    const std::uint64_t min_size = min_sizes_.of(element);
    const std::uint64_t remaining = size_ - pos_;
    if (!array && ((min_size == 0 && count > kMaxZeroSizeElements) ||
                   (min_size != 0 && count > payload_size_ / min_size))) {
      pos_ -= 4;
      malformed("sequence length " + std::to_string(count) + " cannot fit in the remaining " +
                std::to_string(remaining) + " bytes");
    }
    const std::size_t reserve = static_cast<std::size_t>(
        min_size == 0 ? std::min<std::uint64_t>(count, kMaxZeroSizeElements)
                      : std::min<std::uint64_t>(count, remaining / min_size + 1));
    if (element.kind == TypeSpec::Kind::kPrimitive) {
      Value list = Value::primitive_list(element.primitive, array);
      if (count == 0) return list;
      const std::size_t n = primitive_size(element.primitive);
      align(n);
      auto& out = list.scalars();
      if (n == 1 && element.primitive != Primitive::kBool && count <= size_ - pos_) {
        out.resize(count);
        for (std::uint32_t i = 0; i < count; ++i) {
          out[i] = scalar_from_bits(element.primitive, data_[pos_ + i]);
        }
        pos_ += count;
        return list;
      }
      out.reserve(reserve);
      for (std::uint32_t i = 0; i < count; ++i) {
        if (n > size_ - pos_ || element.primitive == Primitive::kBool) {
          PathScope scope(path_, i);
          out.push_back(read_primitive(element.primitive, true));
        } else {
          out.push_back(read_primitive(element.primitive, true));
        }
      }
      return list;
    }
    Value list = Value::list(array);
    auto& out = list.elements();
    out.reserve(reserve);
    for (std::uint32_t i = 0; i < count; ++i) {
      PathScope scope(path_, i);
      out.push_back(read(element, depth + 1));
    }
    return list;
  }

  const TypeRegistry& registry_;
  const StructDef& root_;
  const std::uint8_t* payload_;
  std::size_t payload_size_;
  const DecodeOptions& options_;
  const std::uint8_t* data_{nullptr};
  std::size_t size_{0};
  std::size_t pos_{0};
  bool swap_{false};
  std::size_t max_align_{kMaxAlignXcdr1};
  bool xcdr2_{false};
  FieldPath path_;
  MinSizes min_sizes_;
};

// ---- defaults ----------------------------------------------------------------------------

Value default_of(const TypeRegistry& registry, const TypeSpec& t);

Value default_struct(const TypeRegistry& registry, const StructDef& def) {
  Value v = Value::structure(def.name);
  for (const auto& f : def.fields) v.add_field(f.name, default_of(registry, f.type));
  return v;
}

Value default_of(const TypeRegistry& registry, const TypeSpec& t) {
  switch (t.kind) {
    case TypeSpec::Kind::kPrimitive:
      return Value::primitive(t.primitive, Scalar{});
    case TypeSpec::Kind::kString:
      return Value::string("");
    case TypeSpec::Kind::kStruct:
      return default_struct(registry, registry.at(t.struct_name));
    case TypeSpec::Kind::kSequence:
      return t.element->kind == TypeSpec::Kind::kPrimitive
                 ? Value::primitive_list(t.element->primitive, false)
                 : Value::list(false);
    case TypeSpec::Kind::kArray: {
      if (t.element->kind == TypeSpec::Kind::kPrimitive) {
        Value list = Value::primitive_list(t.element->primitive, true);
        list.scalars().assign(t.bound, Scalar{});
        return list;
      }
      Value list = Value::list(true);
      const Value element = default_of(registry, *t.element);
      list.elements().assign(t.bound, element);
      return list;
    }
  }
  return Value();
}

// ---- YAML input --------------------------------------------------------------------------

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

class YamlReader {
 public:
  YamlReader(const TypeRegistry& registry, const StructDef& root)
      : registry_(registry), path_(root.short_name()) {}

  Value read_struct(const StructDef& def, const YAML::Node& node) {
    if (!node.IsDefined() || node.IsNull()) return default_struct(registry_, def);
    if (!node.IsMap()) {
      fail("expected a map of the fields of " + def.name + ", got " + node_kind(node));
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
      if (def.find_field(key) == nullptr) {
        std::string valid;
        for (const auto& f : def.fields) valid += (valid.empty() ? "" : ", ") + f.name;
        fail("unknown field '" + key + "' in " + def.name + " (valid fields: " + valid + ")");
      }
    }
    Value v = Value::structure(def.name);
    for (const auto& f : def.fields) {
      PathScope scope(path_, f.name);
      v.add_field(f.name, read(f.type, node[f.name]));
    }
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw EncodeError(path_.str() + ": " + message);
  }

  static std::string node_kind(const YAML::Node& n) {
    if (n.IsMap()) return "a map";
    if (n.IsSequence()) return "a list";
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    return "null";
  }

  Value read(const TypeSpec& t, const YAML::Node& node) {
    if (!node.IsDefined() || node.IsNull()) return default_of(registry_, t);
    switch (t.kind) {
      case TypeSpec::Kind::kPrimitive:
        return Value::primitive(t.primitive, read_scalar(t.primitive, node));
      case TypeSpec::Kind::kString: {
        if (!node.IsScalar()) fail("expected a string, got " + node_kind(node));
        const std::string& s = node.Scalar();
        if (s.find('\0') != std::string::npos) fail("strings cannot contain NUL characters");
        if (t.bound != 0 && s.size() > t.bound) {
          fail("string of length " + std::to_string(s.size()) + " exceeds its bound " +
               std::to_string(t.bound));
        }
        return Value::string(s);
      }
      case TypeSpec::Kind::kStruct:
        return read_struct(registry_.at(t.struct_name), node);
      case TypeSpec::Kind::kSequence:
      case TypeSpec::Kind::kArray: {
        const bool array = t.kind == TypeSpec::Kind::kArray;
        if (!node.IsSequence()) {
          fail(std::string("expected a list (") + t.to_string() + "), got " + node_kind(node));
        }
        const std::size_t n = node.size();
        if (array && n != t.bound) {
          fail("expected exactly " + std::to_string(t.bound) + " elements (" + t.to_string() +
               "), got " + std::to_string(n));
        }
        if (!array && t.bound != 0 && n > t.bound) {
          fail("sequence of " + std::to_string(n) + " elements exceeds its bound " +
               std::to_string(t.bound));
        }
        if (n > std::numeric_limits<std::uint32_t>::max()) fail("too many elements");
        const TypeSpec& element = *t.element;
        if (element.kind == TypeSpec::Kind::kPrimitive) {
          Value list = Value::primitive_list(element.primitive, array);
          list.scalars().reserve(n);
          for (std::size_t i = 0; i < n; ++i) {
            PathScope scope(path_, i);
            const YAML::Node item = node[i];
            if (item.IsNull()) fail("null list element");
            list.push_back(read_scalar(element.primitive, item));
          }
          return list;
        }
        Value list = Value::list(array);
        list.elements().reserve(n);
        for (std::size_t i = 0; i < n; ++i) {
          PathScope scope(path_, i);
          list.push_back(read(element, node[i]));
        }
        return list;
      }
    }
    fail("unknown type kind");
  }

  Scalar read_scalar(Primitive p, const YAML::Node& node) {
    if (!node.IsScalar()) {
      fail(std::string("expected a ") + std::string(primitive_name(p)) + " value, got " +
           node_kind(node));
    }
    const std::string& text = node.Scalar();
    Scalar s{};
    if (p == Primitive::kBool) {
      const std::string l = lower(text);
      if (l == "true" || l == "1") {
        s.i = 1;
      } else if (l == "false" || l == "0") {
        s.i = 0;
      } else {
        fail("expected a boolean (true/false), got '" + text + "'");
      }
      return s;
    }
    if (is_floating(p)) {
      s.d = parse_floating(p, text);
      return s;
    }
    if (p == Primitive::kChar && text.size() == 1 &&
        !std::isdigit(static_cast<unsigned char>(text[0]))) {
      s.i = static_cast<std::int8_t>(text[0]);
      return s;
    }
    return parse_integer(p, text);
  }

  double parse_floating(Primitive p, const std::string& text) {
    const std::string l = lower(text);
    double v = 0.0;
    if (l == ".nan" || l == "nan") {
      v = std::numeric_limits<double>::quiet_NaN();
    } else if (l == ".inf" || l == "+.inf" || l == "inf" || l == "+inf") {
      v = std::numeric_limits<double>::infinity();
    } else if (l == "-.inf" || l == "-inf") {
      v = -std::numeric_limits<double>::infinity();
    } else {
      if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) {
        fail("expected a number (" + std::string(primitive_name(p)) + "), got '" + text + "'");
      }
      errno = 0;
      char* end = nullptr;
      v = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0' || std::isnan(v) || std::isinf(v)) {
        if (errno == ERANGE && end != text.c_str() && *end == '\0') {
          fail("'" + text + "' is out of range for " + std::string(primitive_name(p)));
        }
        fail("expected a number (" + std::string(primitive_name(p)) + "), got '" + text + "'");
      }
    }
    if (p == Primitive::kFloat32) {
      // Out of range only if it does not round to a finite float: FLT_MAX printed with 9
      // significant digits (3.40282347e+38) reads back as a double a little above FLT_MAX
      // (found by fuzz_cdr_codec: a YAML round trip of -FLT_MAX failed).
      if (std::isfinite(v) && std::isinf(static_cast<float>(v))) {
        fail("'" + text + "' is out of range for float");
      }
      v = static_cast<double>(static_cast<float>(v));
    }
    return v;
  }

  Scalar parse_integer(Primitive p, const std::string& text) {
    std::size_t i = 0;
    bool negative = false;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
      negative = text[i] == '-';
      ++i;
    }
    int base = 10;
    if (i + 1 < text.size() && text[i] == '0' && (text[i + 1] == 'x' || text[i + 1] == 'X')) {
      base = 16;
      i += 2;
    }
    const std::string digits = text.substr(i);
    const bool valid = !digits.empty() && std::all_of(digits.begin(), digits.end(), [base](char c) {
      return base == 16 ? std::isxdigit(static_cast<unsigned char>(c)) != 0
                        : std::isdigit(static_cast<unsigned char>(c)) != 0;
    });
    const std::string type(primitive_name(p));
    if (!valid) fail("expected an integer (" + type + "), got '" + text + "'");
    errno = 0;
    const unsigned long long magnitude = std::strtoull(digits.c_str(), nullptr, base);
    const bool overflow = errno == ERANGE;
    const unsigned bits = static_cast<unsigned>(primitive_size(p) * 8);
    Scalar s{};
    if (is_unsigned_integer(p)) {
      const std::uint64_t max =
          bits == 64 ? std::numeric_limits<std::uint64_t>::max() : (std::uint64_t{1} << bits) - 1;
      if (overflow || (negative && magnitude != 0) || magnitude > max) {
        fail("'" + text + "' is out of range for " + type + " [0, " + std::to_string(max) + "]");
      }
      s.u = magnitude;
      return s;
    }
    const std::int64_t max =
        bits == 64 ? std::numeric_limits<std::int64_t>::max() : (std::int64_t{1} << (bits - 1)) - 1;
    const std::uint64_t limit = static_cast<std::uint64_t>(max) + (negative ? 1 : 0);
    if (overflow || magnitude > limit) {
      fail("'" + text + "' is out of range for " + type + " [" + std::to_string(-max - 1) + ", " +
           std::to_string(max) + "]");
    }
    s.i =
        negative ? static_cast<std::int64_t>(0 - magnitude) : static_cast<std::int64_t>(magnitude);
    return s;
  }

  const TypeRegistry& registry_;
  FieldPath path_;
};

// ---- encoding ----------------------------------------------------------------------------

class Encoder {
 public:
  Encoder(const TypeRegistry& registry, const StructDef& root)
      : registry_(registry), path_(root.short_name()) {
    out_ = {0x00, 0x01, 0x00, 0x00};  // CDR_LE, no options
  }

  std::vector<std::uint8_t> run(const StructDef& root, const Value& v) {
    write_struct(root, v);
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw EncodeError(path_.str() + ": " + message);
  }

  void align(std::size_t n) {
    while ((out_.size() - kEncapsulationHeaderSize) % n != 0) out_.push_back(0);
  }

  void write_raw(std::uint64_t raw, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      out_.push_back(static_cast<std::uint8_t>(raw >> (8 * i)));  // little endian
    }
  }

  void write_u32(std::uint32_t v) {
    align(4);
    write_raw(v, 4);
  }

  void write_struct(const StructDef& def, const Value& v) {
    if (!v.is_struct())
      fail(std::string("expected struct ") + def.name + ", got " + kind_with_article(v.kind()));
    if (v.type_name() != def.name) {
      fail("expected a value of " + def.name + ", got one of " + v.type_name());
    }
    if (v.field_count() != def.fields.size()) {
      fail("value has " + std::to_string(v.field_count()) + " fields, " + def.name + " has " +
           std::to_string(def.fields.size()));
    }
    for (std::size_t i = 0; i < def.fields.size(); ++i) {
      const Field& f = def.fields[i];
      PathScope scope(path_, f.name);
      if (v.field_name(i) != f.name) {
        fail("value has field '" + v.field_name(i) + "' where " + def.name + " has '" + f.name +
             "'");
      }
      write(f.type, v.field(i));
    }
  }

  void write(const TypeSpec& t, const Value& v) {
    switch (t.kind) {
      case TypeSpec::Kind::kPrimitive: {
        if (v.kind() != Value::Kind::kPrimitive || v.primitive() != t.primitive) {
          fail("expected " + t.to_string() + ", got " +
               (v.kind() == Value::Kind::kPrimitive ? std::string(primitive_name(v.primitive()))
                                                    : kind_with_article(v.kind())));
        }
        const std::size_t n = primitive_size(t.primitive);
        align(n);
        write_raw(bits_from_scalar(t.primitive, v.bits()), n);
        return;
      }
      case TypeSpec::Kind::kString: {
        if (v.kind() != Value::Kind::kString)
          fail(std::string("expected a string, got ") + kind_with_article(v.kind()));
        const std::string& s = v.as_string();
        if (s.find('\0') != std::string::npos) fail("strings cannot contain NUL characters");
        if (t.bound != 0 && s.size() > t.bound)
          fail("string exceeds its bound " + std::to_string(t.bound));
        if (s.size() >= std::numeric_limits<std::uint32_t>::max()) fail("string too long");
        write_u32(static_cast<std::uint32_t>(s.size() + 1));
        out_.insert(out_.end(), s.begin(), s.end());
        out_.push_back(0);
        return;
      }
      case TypeSpec::Kind::kStruct:
        write_struct(registry_.at(t.struct_name), v);
        return;
      case TypeSpec::Kind::kSequence:
      case TypeSpec::Kind::kArray: {
        const bool array = t.kind == TypeSpec::Kind::kArray;
        const Value::Kind want = array ? Value::Kind::kArray : Value::Kind::kSequence;
        if (v.kind() != want)
          fail("expected " + t.to_string() + ", got " + kind_with_article(v.kind()));
        const std::size_t n = v.size();
        if (array && n != t.bound) {
          fail("array needs " + std::to_string(t.bound) + " elements, value has " +
               std::to_string(n));
        }
        if (!array) {
          if ((t.bound != 0 && n > t.bound) || n > std::numeric_limits<std::uint32_t>::max()) {
            fail("sequence of " + std::to_string(n) + " elements is too long");
          }
          write_u32(static_cast<std::uint32_t>(n));
        }
        const TypeSpec& element = *t.element;
        if (element.kind == TypeSpec::Kind::kPrimitive) {
          if (!v.packed() || v.primitive() != element.primitive) {
            fail("expected elements of type " + element.to_string());
          }
          if (n == 0) return;
          const std::size_t size = primitive_size(element.primitive);
          align(size);
          out_.reserve(out_.size() + n * size);
          for (const Scalar& s : v.scalars())
            write_raw(bits_from_scalar(element.primitive, s), size);
          return;
        }
        if (v.packed()) fail("expected elements of type " + element.to_string());
        for (std::size_t i = 0; i < n; ++i) {
          PathScope scope(path_, i);
          write(element, v.elements()[i]);
        }
        return;
      }
    }
  }

  const TypeRegistry& registry_;
  FieldPath path_;
  std::vector<std::uint8_t> out_;
};

}  // namespace

Value decode(const TypeRegistry& registry, std::string_view type_name, const std::uint8_t* data,
             std::size_t size, const DecodeOptions& options) {
  const StructDef& def = registry.at(type_name);
  Decoder decoder(registry, def, data, size, options);
  return decoder.run();
}

Value decode(const TypeRegistry& registry, std::string_view type_name,
             const std::vector<std::uint8_t>& payload, const DecodeOptions& options) {
  return decode(registry, type_name, payload.data(), payload.size(), options);
}

Value default_value(const TypeRegistry& registry, std::string_view type_name) {
  return default_struct(registry, registry.at(type_name));
}

Value from_yaml(const TypeRegistry& registry, std::string_view type_name,
                const YAML::Node& fields) {
  const StructDef& def = registry.at(type_name);
  YamlReader reader(registry, def);
  return reader.read_struct(def, fields);
}

std::vector<std::uint8_t> encode(const TypeRegistry& registry, const Value& sample) {
  if (!sample.is_struct()) throw EncodeError("encode: the sample must be a struct value");
  const StructDef& def = registry.at(sample.type_name());
  Encoder encoder(registry, def);
  return encoder.run(def, sample);
}

std::vector<std::uint8_t> encode(const TypeRegistry& registry, std::string_view type_name,
                                 const YAML::Node& fields) {
  return encode(registry, from_yaml(registry, type_name, fields));
}

}  // namespace hyfcq::introspection
