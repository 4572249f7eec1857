// Small text helpers for user-facing messages.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/base/input_error.hpp"

namespace aspomdp {

size_t edit_distance(std::string_view a, std::string_view b);

// " (did you mean \"x\"?)" for the closest candidate within a plausible typo distance,
// otherwise "". Appended to "unknown ..." errors.
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

// The error for a name that is not in a table: "unknown KIND "NAME" (did you mean "X"?);
// known: a, b, c".
InputError unknown_name(std::string_view kind, std::string_view name,
                        const std::vector<std::string>& known);

// The `.name` of every entry of `table`, in order.
template <class Table>
std::vector<std::string> names_of(const Table& table) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.emplace_back(entry.name);
  return names;
}

// The entry of `table` whose `.name` is `name`; throws unknown_name otherwise. Every table of
// named things (strategies, parameters, metrics, perceptions, approaches) is searched this way.
template <class Table>
const auto& find_named(const Table& table, std::string_view name, std::string_view kind) {
  for (const auto& entry : table) {
    if (entry.name == name) return entry;
  }
  throw unknown_name(kind, name, names_of(table));
}

// The items separated by `separator`: "a, b, c".
std::string join(const std::vector<std::string>& items, std::string_view separator = ", ");

// Calls `line` for every line of `text`, without its newline.
template <class F>
void for_each_line(std::string_view text, F&& line) {
  size_t start = 0;
  while (start < text.size()) {
    const size_t newline = text.find('\n', start);
    const size_t end = newline == std::string_view::npos ? text.size() : newline;
    line(text.substr(start, end - start));
    start = end + 1;
  }
}

// The non-empty pieces of `text` between any of the `separators` characters.
std::vector<std::string> split(std::string_view text, std::string_view separators);

// A name usable as an ASP constant: starts with a lowercase letter, then letters, digits, '_'.
bool is_asp_identifier(std::string_view name);

// A number as a person would write it in a message: 6 significant digits (1e+05, 0.25).
std::string readable_number(double x);

// The shortest text that reads back as the same double; "" for NaN (an empty CSV cell).
std::string format_number(double x);
// The same for a message: NaN is "NaN" there, not nothing ("time_limit = NaN: ...").
std::string number_in_message(double x);

}  // namespace aspomdp
