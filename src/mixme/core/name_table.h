#pragma once
// The names and the key help of a table chosen by name (integrators, rewards, descriptors):
// any range whose entries, or pointers to entries, have `const char* name` and
// `const char* help`. One place spells out how such a table reads in messages and help.

#include <iterator>
#include <string>
#include <type_traits>
#include <vector>

namespace mixme {
namespace detail {

template <class Entry>
const auto& table_entry(const Entry& entry) {
  if constexpr (std::is_pointer_v<Entry>) {
    return *entry;
  } else {
    return entry;
  }
}

}  // namespace detail

// The entries' names in table order.
template <class Table>
std::vector<std::string> table_names(const Table& table) {
  std::vector<std::string> names;
  names.reserve(std::size(table));
  for (const auto& entry : table) names.emplace_back(detail::table_entry(entry).name);
  return names;
}

// "a (help of a) | b (help of b)": the help text of a config key naming one entry.
template <class Table>
std::string table_help(const Table& table) {
  std::string help;
  for (const auto& entry : table) {
    if (!help.empty()) help += " | ";
    help +=
        std::string(detail::table_entry(entry).name) + " (" + detail::table_entry(entry).help + ")";
  }
  return help;
}

}  // namespace mixme
