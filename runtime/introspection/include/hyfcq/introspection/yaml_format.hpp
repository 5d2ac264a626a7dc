#pragma once
/// @file Human-readable rendering of Values (like `ros2 topic echo`) and of type layouts.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "hyfcq/introspection/type_registry.hpp"
#include "hyfcq/introspection/value.hpp"

namespace YAML {
class Node;
}

namespace hyfcq::introspection {

/// Rendering options of to_yaml.
struct YamlOptions {
  /// Print at most this many elements of a list (0 = all); the rest is noted in a comment.
  std::size_t max_list_elements{0};
};

/// Block YAML of a Value: nested structs as nested maps, lists of primitives and strings in
/// flow style `[1.0, 2.0]`, lists of structs as block lists. Floats use the shortest text that
/// reads back to the same value (always with a '.', 'e' or a special .nan/.inf/-.inf);
/// strings are double-quoted. Without truncation the text parses back (YAML::Load +
/// from_yaml) to the same Value. Ends with a newline.
std::string to_yaml(const Value& value, const YamlOptions& options = {});

/// The Value as a YAML::Node (maps, sequences; scalars hold the same text as to_yaml).
YAML::Node to_yaml_node(const Value& value);

/// Shortest round-trip text of a number as to_yaml writes it ("1.0", "0.1", "-3", ".nan").
std::string format_scalar(Primitive p, Scalar bits);

/// Names of the top-level fields of a struct type, in declaration order.
/// @throws UnknownTypeError
std::vector<std::string> field_names(const TypeRegistry& registry, std::string_view type_name);

/// Dotted paths of every leaf field ("header.stamp_ns", "position_m.x", "points_xyz_m"); a
/// sequence or array is one leaf.
std::vector<std::string> field_paths(const TypeRegistry& registry, std::string_view type_name);

/// A YAML skeleton of the type (every field at its default, which is valid input for
/// from_yaml) with each field's IDL type and comment as a trailing `#` comment, and a header
/// line naming the scoped and the DDS type name. For `hyfcq topic pub --help-type`.
/// @throws UnknownTypeError
std::string describe(const TypeRegistry& registry, std::string_view type_name);

}  // namespace hyfcq::introspection
