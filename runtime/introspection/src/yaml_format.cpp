#include "hyfcq/introspection/yaml_format.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "hyfcq/introspection/cdr_codec.hpp"

namespace hyfcq::introspection {
namespace {

/// Column at which describe() starts its trailing comments.
constexpr std::size_t kCommentColumn = 40;

/// Shortest "%.*g" text that reads back to exactly `v` (as float when `single`).
std::string shortest_float(double v, bool single) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[40];
  const int max_digits = single ? 9 : 17;
  for (int digits = 1; digits <= max_digits; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    const bool exact = single ? std::strtof(buf, nullptr) == static_cast<float>(v)
                              : std::strtod(buf, nullptr) == v;
    if (exact) break;
  }
  std::string s(buf);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

bool all_strings(const Value& list) {
  if (list.packed()) return false;
  for (const auto& e : list.elements()) {
    if (e.kind() != Value::Kind::kString) return false;
  }
  return true;
}

/// Values written on the key's line.
bool is_inline(const Value& v) {
  switch (v.kind()) {
    case Value::Kind::kPrimitive:
    case Value::Kind::kString:
      return true;
    case Value::Kind::kStruct:
      return v.field_count() == 0;
    case Value::Kind::kSequence:
    case Value::Kind::kArray:
      return v.size() == 0 || v.packed() || all_strings(v);
  }
  return true;
}

/// Flow-style text of any value; lists cut at `max` elements (0 = all), `omitted` gets the
/// number left out.
std::string flow_text(const Value& v, std::size_t max, std::size_t* omitted) {
  switch (v.kind()) {
    case Value::Kind::kPrimitive:
      return format_scalar(v.primitive(), v.bits());
    case Value::Kind::kString:
      return quote(v.as_string());
    case Value::Kind::kStruct: {
      std::string out = "{";
      for (std::size_t i = 0; i < v.field_count(); ++i) {
        out += (i == 0 ? "" : ", ") + v.field_name(i) + ": " + flow_text(v.field(i), max, nullptr);
      }
      return out + "}";
    }
    case Value::Kind::kSequence:
    case Value::Kind::kArray: {
      const std::size_t n = v.size();
      const std::size_t shown = max == 0 ? n : std::min(n, max);
      if (omitted != nullptr) *omitted = n - shown;
      std::string out = "[";
      for (std::size_t i = 0; i < shown; ++i) {
        if (i != 0) out += ", ";
        if (v.packed()) {
          out += format_scalar(v.primitive(), v.scalars()[i]);
        } else {
          out += flow_text(v.elements()[i], max, nullptr);
        }
      }
      return out + "]";
    }
  }
  return "";
}

std::string omitted_note(std::size_t omitted) {
  return omitted == 0 ? std::string() : "  # ... " + std::to_string(omitted) + " more elements";
}

void write_block(const Value& v, std::size_t indent, std::string& out, const YamlOptions& opt) {
  const std::string pad(indent, ' ');
  if (v.is_struct()) {
    for (std::size_t i = 0; i < v.field_count(); ++i) {
      const Value& child = v.field(i);
      out += pad + v.field_name(i) + ":";
      if (is_inline(child)) {
        std::size_t omitted = 0;
        const std::string text = flow_text(child, opt.max_list_elements, &omitted);
        out += " " + text + omitted_note(omitted) + "\n";
      } else {
        out += "\n";
        write_block(child, indent + 2, out, opt);
      }
    }
    return;
  }
  // A block list.
  const std::size_t n = v.size();
  const std::size_t shown = opt.max_list_elements == 0 ? n : std::min(n, opt.max_list_elements);
  for (std::size_t i = 0; i < shown; ++i) {
    const Value element = v.at(i);
    if (is_inline(element)) {
      std::size_t omitted = 0;
      const std::string text = flow_text(element, opt.max_list_elements, &omitted);
      out += pad + "- " + text + omitted_note(omitted) + "\n";
    } else {
      std::string sub;
      write_block(element, indent + 2, sub, opt);
      sub.replace(indent, 2, "- ");
      out += sub;
    }
  }
  if (shown < n) out += pad + "# ... " + std::to_string(n - shown) + " more elements\n";
}

void collect_paths(const TypeRegistry& registry, const StructDef& def, const std::string& prefix,
                   std::vector<std::string>& out) {
  for (const auto& f : def.fields) {
    const std::string path = prefix.empty() ? f.name : prefix + "." + f.name;
    if (f.type.kind == TypeSpec::Kind::kStruct) {
      collect_paths(registry, registry.at(f.type.struct_name), path, out);
    } else {
      out.push_back(path);
    }
  }
}

void append_commented(std::string& out, const std::string& line, const std::string& comment) {
  out += line;
  if (!comment.empty()) {
    out += std::string(line.size() < kCommentColumn ? kCommentColumn - line.size() : 2, ' ');
    out += "# " + comment;
  }
  out += "\n";
}

void describe_struct(const TypeRegistry& registry, const StructDef& def, std::size_t indent,
                     std::string& out) {
  const std::string pad(indent, ' ');
  const Value defaults = default_value(registry, def.name);
  for (const auto& f : def.fields) {
    const std::string comment = f.type.to_string() + (f.comment.empty() ? "" : ": " + f.comment);
    if (f.type.kind == TypeSpec::Kind::kStruct) {
      const StructDef& child = registry.at(f.type.struct_name);
      if (child.fields.empty()) {
        append_commented(out, pad + f.name + ": {}", comment);
      } else {
        append_commented(out, pad + f.name + ":", comment);
        describe_struct(registry, child, indent + 2, out);
      }
      continue;
    }
    const std::string text = flow_text(defaults[f.name], 0, nullptr);
    append_commented(out, pad + f.name + ": " + text, comment);
    const TypeSpec* element = &f.type;
    while (element->kind == TypeSpec::Kind::kSequence || element->kind == TypeSpec::Kind::kArray) {
      element = element->element.get();
    }
    if (f.type.kind == TypeSpec::Kind::kSequence && element->kind == TypeSpec::Kind::kStruct) {
      out += pad + "#   each element: " +
             flow_text(default_value(registry, element->struct_name), 0, nullptr) + "\n";
    }
  }
}

}  // namespace

std::string format_scalar(Primitive p, Scalar bits) {
  if (p == Primitive::kBool) return bits.i != 0 ? "true" : "false";
  if (is_floating(p)) return shortest_float(bits.d, p == Primitive::kFloat32);
  if (is_unsigned_integer(p)) return std::to_string(bits.u);
  return std::to_string(bits.i);
}

std::string to_yaml(const Value& value, const YamlOptions& options) {
  std::string out;
  if (is_inline(value)) {
    std::size_t omitted = 0;
    const std::string text = flow_text(value, options.max_list_elements, &omitted);
    return text + omitted_note(omitted) + "\n";
  }
  write_block(value, 0, out, options);
  return out;
}

YAML::Node to_yaml_node(const Value& value) {
  switch (value.kind()) {
    case Value::Kind::kPrimitive:
      return YAML::Node(format_scalar(value.primitive(), value.bits()));
    case Value::Kind::kString:
      return YAML::Node(value.as_string());
    case Value::Kind::kStruct: {
      YAML::Node node(YAML::NodeType::Map);
      for (std::size_t i = 0; i < value.field_count(); ++i) {
        node[value.field_name(i)] = to_yaml_node(value.field(i));
      }
      return node;
    }
    case Value::Kind::kSequence:
    case Value::Kind::kArray: {
      YAML::Node node(YAML::NodeType::Sequence);
      if (value.packed()) {
        for (const Scalar& s : value.scalars()) {
          node.push_back(YAML::Node(format_scalar(value.primitive(), s)));
        }
        node.SetStyle(YAML::EmitterStyle::Flow);
      } else {
        for (const auto& e : value.elements()) node.push_back(to_yaml_node(e));
      }
      return node;
    }
  }
  return YAML::Node();
}

std::vector<std::string> field_names(const TypeRegistry& registry, std::string_view type_name) {
  std::vector<std::string> names;
  for (const auto& f : registry.at(type_name).fields) names.push_back(f.name);
  return names;
}

std::vector<std::string> field_paths(const TypeRegistry& registry, std::string_view type_name) {
  std::vector<std::string> paths;
  collect_paths(registry, registry.at(type_name), "", paths);
  return paths;
}

std::string describe(const TypeRegistry& registry, std::string_view type_name) {
  const StructDef& def = registry.at(type_name);
  std::string out = "# " + def.name + " (DDS type " + to_dds_type_name(def.name) + ")\n";
  describe_struct(registry, def, 0, out);
  return out;
}

}  // namespace hyfcq::introspection
