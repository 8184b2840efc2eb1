#pragma once
// An enum's names in one table, {value, name} per value in the order users see: the list of
// valid names, the name of a value and the parse of a config value, with the InputError
// that lists the valid names, all from that table.

#include <cstddef>
#include <string>
#include <vector>

#include "mixme/core/error.h"
#include "mixme/core/name_table.h"

namespace mixme {

template <class Enum>
struct EnumName {
  Enum value;
  const char* name;
};

// The names in table order.
template <class Enum, std::size_t N>
std::vector<std::string> enum_names(const EnumName<Enum> (&table)[N]) {
  return table_names(table);
}

// The name of value; "unknown" if the table lacks it.
template <class Enum, std::size_t N>
const char* enum_name(const EnumName<Enum> (&table)[N], Enum value) {
  for (const EnumName<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "unknown";
}

// The value named `name`; throws InputError "unknown <what> '<name>' (valid: ...)".
template <class Enum, std::size_t N>
Enum parse_enum(const EnumName<Enum> (&table)[N], const std::string& what,
                const std::string& name) {
  for (const EnumName<Enum>& entry : table) {
    if (name == entry.name) return entry.value;
  }
  fail_unknown(what, name, enum_names(table));
}

}  // namespace mixme
