// Reading user JSON with errors that name the file and the entry: "FILE: WHERE: problem".
#pragma once

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/base/input_error.hpp"
#include "core/base/text.hpp"

namespace aspomdp {

// The fields of one JSON object. Unknown keys are refused with a suggestion: a typo would
// otherwise silently fall back to a default.
class JsonFields {
 public:
  JsonFields(const nlohmann::json& object, std::string where, std::string source,
             std::vector<std::string> known)
      : object_(object), where_(std::move(where)), source_(std::move(source)) {
    if (!object.is_object()) fail("expected a JSON object");
    for (const auto& [key, value] : object.items()) {
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        throw InputError(source_ + ": " + where_ + ": unknown key \"" + key + "\"" +
                         did_you_mean(key, known) + "; valid keys: " + join(known));
      }
      // null is not "the default": a value left out is (width null once became 5).
      if (value.is_null()) fail("\"" + key + "\" is null; leave it out to take its default");
    }
  }

  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(source_ + ": " + where_ + ": " + problem);
  }
  const std::string& where() const { return where_; }
  const std::string& source() const { return source_; }
  std::string at(const std::string& key) const { return where_ + "." + key; }
  bool has(const char* key) const { return object_.contains(key) && !object_[key].is_null(); }
  const nlohmann::json& get(const char* key) const {
    if (!object_.contains(key)) fail(std::string("missing key \"") + key + "\"");
    return object_[key];
  }
  std::string string(const char* key) const {
    const nlohmann::json& v = get(key);
    if (!v.is_string()) fail(std::string("\"") + key + "\" must be a string");
    return v.get<std::string>();
  }
  std::vector<std::string> strings(const char* key, bool required) const {
    if (!required && !has(key)) return {};
    const nlohmann::json& v = get(key);
    if (!v.is_array()) fail(std::string("\"") + key + "\" must be a list of strings");
    std::vector<std::string> out;
    for (const nlohmann::json& e : v) {
      if (!e.is_string()) fail(std::string("\"") + key + "\" must be a list of strings");
      out.push_back(e.get<std::string>());
    }
    return out;
  }
  // A number in [lo, hi]; `fallback` when the key is absent.
  double number(const char* key, double fallback, double lo, double hi) const {
    if (!has(key)) return fallback;
    const nlohmann::json& v = get(key);
    if (!v.is_number()) fail(std::string("\"") + key + "\" must be a number");
    const double x = v.get<double>();
    if (!(x >= lo && x <= hi)) {
      fail(std::string("\"") + key + "\" = " + v.dump() + " is outside [" + readable_number(lo) +
           ", " + readable_number(hi) + "]");
    }
    return x;
  }
  double probability(const char* key, double fallback) const { return number(key, fallback, 0, 1); }
  // A threshold strictly between 0 and 1 (tau+, say).
  double open_probability(const char* key, double fallback) const {
    const double x = number(key, fallback, 0, 1);
    if (!(x > 0 && x < 1))
      fail(std::string("\"") + key + "\" = " + get(key).dump() + ": must lie in (0, 1)");
    return x;
  }
  int integer(const char* key, int fallback, int lo, int hi) const {
    if (!has(key)) return fallback;
    const nlohmann::json& v = get(key);
    if (!v.is_number_integer()) fail(std::string("\"") + key + "\" must be an integer");
    const long long x = v.get<long long>();
    if (x < lo || x > hi) {
      fail(std::string("\"") + key + "\" = " + v.dump() + " is outside [" + std::to_string(lo) +
           ", " + std::to_string(hi) + "]");
    }
    return static_cast<int>(x);
  }

 private:
  const nlohmann::json& object_;
  std::string where_;
  std::string source_;
};

}  // namespace aspomdp
