#pragma once
/// @file Internal: the IDL subset parser behind TypeRegistry::add_idl.

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hyfcq/introspection/type_registry.hpp"

namespace hyfcq::introspection::detail {

/// What one IDL text defines, in declaration order. Struct references are resolved to scoped
/// names and typedefs are expanded.
struct ParsedIdl {
  std::vector<StructDef> structs;
  std::vector<std::pair<std::string, TypeSpec>> typedefs;
  std::vector<std::pair<std::string, std::int64_t>> constants;
};

/// Parses `text`; names not defined in it are looked up in `existing`.
/// @throws IdlError
ParsedIdl parse_idl(std::string_view text, const std::string& source, const TypeRegistry& existing);

/// Structural equality of two struct definitions (names and member types; not comments).
bool same_definition(const StructDef& a, const StructDef& b);

}  // namespace hyfcq::introspection::detail
