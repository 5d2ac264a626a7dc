#include "hyfcq/introspection/type_registry.hpp"

#include <functional>
#include <set>
#include <utility>

#include "idl_parser.hpp"

namespace hyfcq::introspection {

std::string_view primitive_name(Primitive p) {
  switch (p) {
    case Primitive::kBool:
      return "boolean";
    case Primitive::kOctet:
      return "octet";
    case Primitive::kChar:
      return "char";
    case Primitive::kInt8:
      return "int8";
    case Primitive::kUint8:
      return "uint8";
    case Primitive::kInt16:
      return "int16";
    case Primitive::kUint16:
      return "uint16";
    case Primitive::kInt32:
      return "int32";
    case Primitive::kUint32:
      return "uint32";
    case Primitive::kInt64:
      return "int64";
    case Primitive::kUint64:
      return "uint64";
    case Primitive::kFloat32:
      return "float";
    case Primitive::kFloat64:
      return "double";
  }
  return "?";
}

std::string TypeSpec::to_string() const {
  switch (kind) {
    case Kind::kPrimitive:
      return std::string(primitive_name(primitive));
    case Kind::kString:
      return bound == 0 ? "string" : "string<" + std::to_string(bound) + ">";
    case Kind::kStruct:
      return struct_name;
    case Kind::kSequence:
      return "sequence<" + element->to_string() +
             (bound == 0 ? std::string() : ", " + std::to_string(bound)) + ">";
    case Kind::kArray: {
      // T[a][b]: collect the dimensions of nested arrays.
      std::string dims = "[" + std::to_string(bound) + "]";
      const TypeSpec* inner = element.get();
      while (inner->kind == Kind::kArray) {
        dims += "[" + std::to_string(inner->bound) + "]";
        inner = inner->element.get();
      }
      return inner->to_string() + dims;
    }
  }
  return "?";
}

TypeSpec TypeSpec::make_primitive(Primitive p) {
  TypeSpec t;
  t.kind = Kind::kPrimitive;
  t.primitive = p;
  return t;
}

TypeSpec TypeSpec::make_string(std::uint32_t bound) {
  TypeSpec t;
  t.kind = Kind::kString;
  t.bound = bound;
  return t;
}

TypeSpec TypeSpec::make_struct(std::string scoped_name) {
  TypeSpec t;
  t.kind = Kind::kStruct;
  t.struct_name = std::move(scoped_name);
  return t;
}

namespace {
/// A sequence or array of `element`: `bound` is the sequence's bound (0 = unbounded) or the
/// array's length.
TypeSpec make_container(TypeSpec::Kind kind, TypeSpec element, std::uint32_t bound) {
  TypeSpec t;
  t.kind = kind;
  t.element = std::make_shared<const TypeSpec>(std::move(element));
  t.bound = bound;
  return t;
}
}  // namespace

TypeSpec TypeSpec::make_sequence(TypeSpec element, std::uint32_t bound) {
  return make_container(Kind::kSequence, std::move(element), bound);
}

TypeSpec TypeSpec::make_array(TypeSpec element, std::uint32_t length) {
  return make_container(Kind::kArray, std::move(element), length);
}

bool operator==(const TypeSpec& a, const TypeSpec& b) {
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case TypeSpec::Kind::kPrimitive:
      return a.primitive == b.primitive;
    case TypeSpec::Kind::kString:
      return a.bound == b.bound;
    case TypeSpec::Kind::kStruct:
      return a.struct_name == b.struct_name;
    case TypeSpec::Kind::kSequence:
    case TypeSpec::Kind::kArray:
      return a.bound == b.bound && *a.element == *b.element;
  }
  return false;
}

const Field* StructDef::find_field(std::string_view field_name) const {
  for (const auto& f : fields) {
    if (f.name == field_name) return &f;
  }
  return nullptr;
}

std::string StructDef::short_name() const {
  const auto pos = name.rfind("::");
  return pos == std::string::npos ? name : name.substr(pos + 2);
}

IdlError::IdlError(const std::string& source, int line, int column, const std::string& message)
    : std::runtime_error(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                         message),
      line_(line),
      column_(column) {}

std::string to_dds_type_name(std::string_view scoped_name) {
  const auto pos = scoped_name.rfind("::");
  if (pos == std::string_view::npos) return "dds_::" + std::string(scoped_name) + "_";
  return std::string(scoped_name.substr(0, pos)) +
         "::dds_::" + std::string(scoped_name.substr(pos + 2)) + "_";
}

std::optional<std::string> from_dds_type_name(std::string_view dds_name) {
  constexpr std::string_view kMarker = "dds_::";
  const auto last = dds_name.rfind("::");
  if (last == std::string_view::npos || dds_name.size() < 2 || dds_name.back() != '_') {
    return std::nullopt;
  }
  const std::string_view head = dds_name.substr(0, last + 2);  // "...::dds_::"
  if (head.size() < kMarker.size() || head.substr(head.size() - kMarker.size()) != kMarker) {
    return std::nullopt;
  }
  const std::string_view prefix = head.substr(0, head.size() - kMarker.size());  // "a::msg::"
  if (!prefix.empty() && (prefix.size() < 2 || prefix.substr(prefix.size() - 2) != "::")) {
    return std::nullopt;
  }
  const std::string_view last_name = dds_name.substr(last + 2, dds_name.size() - last - 3);
  if (last_name.empty()) return std::nullopt;
  return std::string(prefix) + std::string(last_name);
}

void TypeRegistry::add_idl(std::string_view text, const std::string& source) {
  detail::ParsedIdl parsed = detail::parse_idl(text, source, *this);
  // Check for conflicts first so that a failing text adds nothing.
  for (const auto& def : parsed.structs) {
    auto it = structs_.find(def.name);
    if (it != structs_.end() && !detail::same_definition(it->second, def)) {
      throw IdlError(source, def.line, 1,
                     "conflicting redefinition of struct " + def.name + " (first defined at " +
                         it->second.source + ":" + std::to_string(it->second.line) + ")");
    }
  }
  for (const auto& [name, type] : parsed.typedefs) {
    auto it = typedefs_.find(name);
    if (it != typedefs_.end() && it->second != type) {
      throw IdlError(source, 1, 1, "conflicting redefinition of typedef " + name);
    }
  }
  for (const auto& [name, value] : parsed.constants) {
    auto it = constants_.find(name);
    if (it != constants_.end() && it->second != value) {
      throw IdlError(source, 1, 1, "conflicting redefinition of constant " + name);
    }
  }
  // A struct may not contain itself by value (directly or through arrays/other structs).
  std::map<std::string, const StructDef*> merged;
  for (const auto& [name, def] : structs_) merged[name] = &def;
  for (const auto& def : parsed.structs) merged.emplace(def.name, &def);
  std::function<void(const StructDef&, std::set<std::string>&)> check_cycle =
      [&](const StructDef& def, std::set<std::string>& stack) {
        if (!stack.insert(def.name).second) {
          throw IdlError(source, def.line, 1, "struct " + def.name + " contains itself");
        }
        for (const auto& f : def.fields) {
          const TypeSpec* t = &f.type;
          while (t->kind == TypeSpec::Kind::kArray) t = t->element.get();
          if (t->kind == TypeSpec::Kind::kStruct) {
            auto it = merged.find(t->struct_name);
            if (it != merged.end()) check_cycle(*it->second, stack);
          }
        }
        stack.erase(def.name);
      };
  for (const auto& def : parsed.structs) {
    std::set<std::string> stack;
    check_cycle(def, stack);
  }
  for (auto& def : parsed.structs) {
    const std::string name = def.name;
    structs_.emplace(name, std::move(def));
  }
  for (auto& [name, type] : parsed.typedefs) typedefs_.emplace(name, std::move(type));
  for (auto& [name, value] : parsed.constants) constants_.emplace(name, value);
}

void TypeRegistry::add_idl_bundle(const std::map<std::string, std::string>& files) {
  for (const auto& [name, text] : files) add_idl(text, name);
}

const StructDef* TypeRegistry::find(std::string_view name) const noexcept {
  if (name.size() >= 2 && name.substr(0, 2) == "::") name.remove_prefix(2);
  if (auto it = structs_.find(name); it != structs_.end()) return &it->second;
  if (auto plain = from_dds_type_name(name)) {
    if (auto it = structs_.find(*plain); it != structs_.end()) return &it->second;
  }
  return nullptr;
}

const StructDef& TypeRegistry::at(std::string_view name) const {
  if (const StructDef* def = find(name)) return *def;
  std::string wanted(name);
  if (auto plain = from_dds_type_name(name)) wanted = *plain;
  const auto pos = wanted.rfind("::");
  const std::string short_name = pos == std::string::npos ? wanted : wanted.substr(pos + 2);
  std::string similar;
  for (const auto& [scoped, def] : structs_) {
    if (def.short_name() == short_name) similar += (similar.empty() ? "" : ", ") + scoped;
  }
  throw UnknownTypeError("unknown type '" + std::string(name) + "'" +
                         (similar.empty() ? " (" + std::to_string(structs_.size()) + " types known)"
                                          : " (did you mean " + similar + "?)"));
}

std::vector<std::string> TypeRegistry::type_names() const {
  std::vector<std::string> names;
  names.reserve(structs_.size());
  for (const auto& [name, def] : structs_) names.push_back(name);
  return names;
}

const TypeSpec* TypeRegistry::find_typedef(std::string_view scoped_name) const noexcept {
  auto it = typedefs_.find(scoped_name);
  return it == typedefs_.end() ? nullptr : &it->second;
}

std::optional<std::int64_t> TypeRegistry::find_constant(
    std::string_view scoped_name) const noexcept {
  auto it = constants_.find(scoped_name);
  if (it == constants_.end()) return std::nullopt;
  return it->second;
}

}  // namespace hyfcq::introspection
