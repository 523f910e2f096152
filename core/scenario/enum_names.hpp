// One name list per enum: STEPSYNTH_ENUM_NAMES(E, names...) declares the
// names of E's values in the order of its enumerators (index = value) and
// EnumNames(E), which ToString(E) and the scenario schema's enum fields (their
// allowed values and count) read. No enum of the library has a hand-written
// ToString switch beside its list.
#pragma once

#include <array>
#include <cstddef>

#define STEPSYNTH_ENUM_NAMES(E, ...)                 \
  inline constexpr std::array k##E##Names{__VA_ARGS__}; \
  constexpr const auto& EnumNames(E) { return k##E##Names; }

namespace stepsynth {

/// The name of an enum value, from its EnumNames list ("?" if out of range).
template <class E>
  requires requires(E e) { EnumNames(e); }
constexpr const char* ToString(E e) {
  const auto& names = EnumNames(e);
  const auto i = static_cast<std::size_t>(e);
  return i < names.size() ? names[i] : "?";
}

}  // namespace stepsynth
