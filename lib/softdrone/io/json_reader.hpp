#pragma once
// Strict reader for JSON input files (docs/architecture.md): every key must be consumed
// (unknown keys are errors, usually typos), values are type- and range-checked where they
// enter, and every message names the file, the dotted field path and the allowed range.
#include <Eigen/Core>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "softdrone/io/input_error.hpp"

namespace softdrone {

// An interval of allowed values, used in checks and in error messages.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = true;
  bool hi_open = true;

  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range non_negative() {
    return {0.0, std::numeric_limits<double>::infinity(), false, true};
  }
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range any() { return {}; }

  bool contains(double v) const;
  std::string describe() const;  // for example "(0, 180)" or "[0, inf)"
};

class JsonReader {
 public:
  // Parses PATH; throws InputError if it is unreadable, not JSON, or not an object.
  static JsonReader from_file(const std::filesystem::path& path);
  // Wraps an already-parsed object; FIELD_PREFIX is the dotted path of VALUE in FILE.
  JsonReader(nlohmann::json value, std::filesystem::path file, std::string field_prefix = "");

  bool has(const std::string& key) const;
  const std::filesystem::path& file() const { return m_file; }
  // The dotted path of KEY inside this object, for messages ("joints[1].depth_m").
  std::string field(const std::string& key) const;

  double number(const std::string& key, const Range& range = Range::any());
  double number_or(const std::string& key, double fallback, const Range& range = Range::any());
  int integer(const std::string& key, int lo, int hi);
  int integer_or(const std::string& key, int fallback, int lo, int hi);
  bool boolean_or(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string_or(const std::string& key, const std::string& fallback);
  // A string restricted to ALLOWED.
  std::string one_of(const std::string& key, const std::vector<std::string>& allowed);
  std::string one_of_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& allowed);
  Eigen::Vector3d vector3(const std::string& key);
  Eigen::Vector3d vector3_or(const std::string& key, const Eigen::Vector3d& fallback);
  std::vector<double> numbers(const std::string& key, const Range& range = Range::any());
  std::vector<int> indices(const std::string& key, int lo, int hi);
  // A path relative to this file's folder (paths inside JSON are file-relative).
  std::filesystem::path path(const std::string& key);
  // The same, or KEYWORD itself where the string is KEYWORD (e.g. "rom": "auto").
  std::filesystem::path path_or_keyword(const std::string& key, const std::string& keyword);
  std::filesystem::path resolve(const std::filesystem::path& relative) const;

  JsonReader object(const std::string& key);
  std::optional<JsonReader> optional_object(const std::string& key);
  std::vector<JsonReader> objects(const std::string& key);
  // The raw value (marks KEY consumed); for values with several accepted shapes.
  const nlohmann::json& raw(const std::string& key);
  // Reads ELEMENT as a nested object (for arrays and values of several shapes).
  JsonReader nested(const nlohmann::json& element, const std::string& field_path) const;

  // Throws InputError for the first key that no getter consumed.
  void finish() const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  const nlohmann::json& require(const std::string& key);
  nlohmann::json m_value;
  std::filesystem::path m_file;
  std::string m_prefix;
  std::set<std::string> m_consumed;
};

}  // namespace softdrone
