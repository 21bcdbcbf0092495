// The names of an enum's values, written once: a table of (value, name) pairs from which its
// to_string and its parse come, and the "a, b, c" list that errors name (as records.h's Failure,
// policy/config.h's Method and eval's Setting and Group use it).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/error.h"

namespace tudp {

template <class E, std::size_t N>
using NameTable = std::array<std::pair<E, const char*>, N>;

// the name of `e` in `table` ("?" for a value the table does not list, which is a bug)
template <class E, std::size_t N>
constexpr const char* name_in(const NameTable<E, N>& table, E e) {
  for (const auto& [value, name] : table)
    if (value == e) return name;
  return "?";
}

// the value named `name`, if the table has it
template <class E, std::size_t N>
constexpr std::optional<E> find_name(const NameTable<E, N>& table, std::string_view name) {
  for (const auto& [value, n] : table)
    if (name == n) return value;
  return std::nullopt;
}

// "a, b, c", for messages ("expected one of ...")
template <class E, std::size_t N>
std::string names_of(const NameTable<E, N>& table) {
  std::string s;
  for (const auto& [value, name] : table) s += (s.empty() ? "" : ", ") + std::string(name);
  return s;
}

// the names in the table's order, for a command line's choices (CLI::IsMember)
template <class E, std::size_t N>
std::vector<std::string> name_list(const NameTable<E, N>& table) {
  std::vector<std::string> names;
  for (const auto& [value, name] : table) names.emplace_back(name);
  return names;
}

// the value named `name`, or InputError "<what> '<name>': expected one of a, b, c"
template <class E, std::size_t N>
E parse_name(const NameTable<E, N>& table, const std::string& name, const std::string& what) {
  if (const std::optional<E> v = find_name(table, name)) return *v;
  throw InputError(what + " '" + name + "': expected one of " + names_of(table));
}

}  // namespace tudp
