#pragma once
/// @file Enumerator names from a table: how the libraries write their `to_string(Enum)`.
///
///   const char* to_string(SpoolPhase phase) {
///     static constexpr std::array kNames{"idle", "spooling", "lifted", "failed"};
///     return enum_name<SpoolPhase::kFailed>(phase, kNames, "?");
///   }
///
/// The enumerators must count 0, 1, 2, ... in declaration order; the table names them in that
/// order, up to and including `Last`, or the call does not compile.
#include <array>
#include <cstddef>

namespace hyfcq {

/// The name of `value` in `names` (the names of the enumerators 0 .. Last), or `fallback` for
/// a value outside the table.
template <auto Last, size_t N>
constexpr const char* enum_name(decltype(Last) value, const std::array<const char*, N>& names,
                                const char* fallback) {
  static_assert(N == static_cast<size_t>(Last) + 1, "name every enumerator up to Last");
  const auto index = static_cast<size_t>(value);
  return index < N ? names[index] : fallback;
}

}  // namespace hyfcq
