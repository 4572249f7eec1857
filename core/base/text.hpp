// Small text helpers for user-facing error messages.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace aspomdp {

size_t edit_distance(std::string_view a, std::string_view b);

// " (did you mean \"x\"?)" for the closest candidate within a plausible typo distance,
// otherwise "". Appended to "unknown ..." errors.
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

// The items separated by `separator`: "a, b, c".
std::string join(const std::vector<std::string>& items, std::string_view separator = ", ");

// The non-empty pieces of `text` between any of the `separators` characters.
std::vector<std::string> split(std::string_view text, std::string_view separators);

// A name usable as an ASP constant: starts with a lowercase letter, then letters, digits, '_'.
bool is_asp_identifier(std::string_view name);

// A number as a person would write it in a message: 6 significant digits (1e+05, 0.25).
std::string readable_number(double x);

}  // namespace aspomdp
