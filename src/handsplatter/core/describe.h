// One description of an options struct, from which its JSON form (stage keys, result.json's
// recorded parameters) comes:
//
//   struct CarveOptions { double min_inside_fraction = 1.0; int min_views = 2; ... };
//   HS_DESCRIBE(CarveOptions, min_inside_fraction, min_views, min_opacity)
//
// HS_DESCRIBE defines to_json / from_json (nlohmann's NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE) and
// fails to compile when the struct has a member the list lacks: a new option cannot be left
// out of the key that decides whether a stage's old result may be reused. Use it at namespace
// scope in the struct's own namespace. The count works for aggregates whose members are not
// C arrays. std::optional members are null when empty. Enums: HS_DESCRIBE_ENUM below.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace hs::detail {

// Converts to anything: T{AnyField{}, ...} compiles for as many initialisers as T has members.
struct AnyField {
  template <typename T>
  operator T() const;  // never defined: only used in unevaluated requires-expressions
};

template <typename T, typename... Fields>
constexpr std::size_t aggregate_field_count() {
  if constexpr (requires { T{Fields{}..., AnyField{}}; }) {
    return aggregate_field_count<T, Fields..., AnyField>();
  } else {
    return sizeof...(Fields);
  }
}

// The names in "a, b, c" (HS_DESCRIBE's list, stringised).
constexpr std::size_t count_names(const char* list) {
  std::size_t n = 1;
  for (; *list; ++list) n += *list == ',';
  return n;
}

[[noreturn]] inline void throw_unknown_name(const nlohmann::json& j, const char* type) {
  throw nlohmann::json::type_error::create(302, std::string("not a ") + type + ": " + j.dump(),
                                           static_cast<const nlohmann::json*>(nullptr));
}

}  // namespace hs::detail

// An enum's JSON form is its name, through the module's own name functions (`to_name(value)`
// returning a string_view, `from_name(string_view)` an optional): readable in result.json and
// settable by name; an unknown name is a nlohmann::json::type_error, never a silent default.
#define HS_DESCRIBE_ENUM(Type, to_name, from_name)                                       \
  inline void to_json(nlohmann::json& j, Type value) { j = std::string(to_name(value)); } \
  inline void from_json(const nlohmann::json& j, Type& value) {                           \
    const auto parsed = j.is_string() ? from_name(j.get<std::string>()) : std::nullopt;   \
    if (!parsed) ::hs::detail::throw_unknown_name(j, #Type);                              \
    value = *parsed;                                                                      \
  }

#define HS_DESCRIBE(Type, ...)                                                      \
  NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Type, __VA_ARGS__)                             \
  static_assert(::hs::detail::aggregate_field_count<Type>() ==                      \
                    ::hs::detail::count_names(#__VA_ARGS__),                        \
                #Type ": HS_DESCRIBE must list every member");

NLOHMANN_JSON_NAMESPACE_BEGIN
template <typename T>
struct adl_serializer<std::optional<T>> {
  static void to_json(json& j, const std::optional<T>& value) {
    if (value) j = *value;
    else j = nullptr;
  }
  static void from_json(const json& j, std::optional<T>& value) {
    if (j.is_null()) value.reset();
    else value = j.get<T>();
  }
};
NLOHMANN_JSON_NAMESPACE_END
