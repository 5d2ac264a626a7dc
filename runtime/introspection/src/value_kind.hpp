#pragma once
/// @file Internal: how messages of value.cpp and cdr_codec.cpp name a Value's kind.

#include <string>

#include "hyfcq/introspection/value.hpp"

namespace hyfcq::introspection::detail {

/// "primitive", "string", "struct", "sequence" or "array".
const char* value_kind_name(Value::Kind kind);

/// The kind's name after its indefinite article: "a primitive", ..., "an array".
std::string kind_with_article(Value::Kind kind);

}  // namespace hyfcq::introspection::detail
