#include "softdrone/io/json_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace softdrone {
namespace {
std::string format_bound(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string type_name(const nlohmann::json& v) {
  return v.type_name();
}
}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Range::describe() const {
  return std::string(lo_open ? "(" : "[") + format_bound(lo) + ", " + format_bound(hi) +
         (hi_open ? ")" : "]");
}

JsonReader JsonReader::from_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open file for reading");
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/false);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!value.is_object()) throw InputError(path, "", "the top level must be a JSON object");
  return JsonReader(std::move(value), path, "");
}

JsonReader::JsonReader(nlohmann::json value, std::filesystem::path file, std::string field_prefix)
    : m_value(std::move(value)), m_file(std::move(file)), m_prefix(std::move(field_prefix)) {
  if (!m_value.is_object()) {
    throw InputError(m_file, m_prefix, "expected a JSON object, got " + type_name(m_value));
  }
}

bool JsonReader::has(const std::string& key) const {
  return m_value.contains(key);
}

std::string JsonReader::field(const std::string& key) const {
  return m_prefix.empty() ? key : m_prefix + "." + key;
}

void JsonReader::fail(const std::string& key, const std::string& message) const {
  throw InputError(m_file, key.empty() ? m_prefix : field(key), message);
}

const nlohmann::json& JsonReader::require(const std::string& key) {
  if (!m_value.contains(key)) fail(key, "required key is missing");
  m_consumed.insert(key);
  return m_value.at(key);
}

const nlohmann::json& JsonReader::raw(const std::string& key) {
  return require(key);
}

double JsonReader::number(const std::string& key, const Range& range) {
  const auto& v = require(key);
  if (!v.is_number()) fail(key, "expected a number, got " + type_name(v));
  const double x = v.get<double>();
  if (!range.contains(x)) {
    std::ostringstream out;
    out << "value " << x << " is outside the allowed range " << range.describe();
    fail(key, out.str());
  }
  return x;
}

double JsonReader::number_or(const std::string& key, double fallback, const Range& range) {
  return has(key) ? number(key, range) : fallback;
}

int JsonReader::integer(const std::string& key, int lo, int hi) {
  const auto& v = require(key);
  if (!v.is_number_integer()) fail(key, "expected an integer, got " + type_name(v));
  const auto x = v.get<long long>();
  if (x < lo || x > hi) {
    fail(key, "value " + std::to_string(x) + " is outside the allowed range [" +
                  std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(x);
}

int JsonReader::integer_or(const std::string& key, int fallback, int lo, int hi) {
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool JsonReader::boolean_or(const std::string& key, bool fallback) {
  if (!has(key)) return fallback;
  const auto& v = require(key);
  if (!v.is_boolean()) fail(key, "expected true or false, got " + type_name(v));
  return v.get<bool>();
}

std::string JsonReader::string(const std::string& key) {
  const auto& v = require(key);
  if (!v.is_string()) fail(key, "expected a string, got " + type_name(v));
  return v.get<std::string>();
}

std::string JsonReader::string_or(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : fallback;
}

std::string JsonReader::one_of(const std::string& key, const std::vector<std::string>& allowed) {
  const std::string s = string(key);
  for (const auto& a : allowed) {
    if (a == s) return s;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "\"" + s + "\" is not one of: " + list);
}

std::string JsonReader::one_of_or(const std::string& key, const std::string& fallback,
                                  const std::vector<std::string>& allowed) {
  return has(key) ? one_of(key, allowed) : fallback;
}

std::vector<double> JsonReader::numbers(const std::string& key, const Range& range) {
  const auto& v = require(key);
  if (!v.is_array()) fail(key, "expected an array of numbers, got " + type_name(v));
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    if (!v[i].is_number()) fail(item, "expected a number, got " + type_name(v[i]));
    const double x = v[i].get<double>();
    if (!range.contains(x)) {
      std::ostringstream msg;
      msg << "value " << x << " is outside the allowed range " << range.describe();
      fail(item, msg.str());
    }
    out.push_back(x);
  }
  return out;
}

std::vector<int> JsonReader::indices(const std::string& key, int lo, int hi) {
  const auto& v = require(key);
  if (!v.is_array()) fail(key, "expected an array of integers, got " + type_name(v));
  std::vector<int> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    if (!v[i].is_number_integer()) fail(item, "expected an integer, got " + type_name(v[i]));
    const auto x = v[i].get<long long>();
    if (x < lo || x > hi) {
      fail(item, "index " + std::to_string(x) + " is outside the allowed range [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    out.push_back(static_cast<int>(x));
  }
  return out;
}

Eigen::Vector3d JsonReader::vector3(const std::string& key) {
  const auto& v = require(key);
  if (!v.is_array() || v.size() != 3) fail(key, "expected an array of three numbers");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    if (!v[static_cast<std::size_t>(i)].is_number()) {
      fail(key, "expected an array of three numbers");
    }
    out[i] = v[static_cast<std::size_t>(i)].get<double>();
    if (!std::isfinite(out[i])) fail(key, "values must be finite");
  }
  return out;
}

Eigen::Vector3d JsonReader::vector3_or(const std::string& key, const Eigen::Vector3d& fallback) {
  return has(key) ? vector3(key) : fallback;
}

std::filesystem::path JsonReader::resolve(const std::filesystem::path& relative) const {
  if (relative.is_absolute()) return relative;
  return m_file.parent_path() / relative;
}

std::filesystem::path JsonReader::path(const std::string& key) {
  return resolve(string(key));
}

std::filesystem::path JsonReader::path_or_keyword(const std::string& key,
                                                  const std::string& keyword) {
  const std::string s = string(key);
  return s == keyword ? std::filesystem::path(keyword) : resolve(s);
}

JsonReader JsonReader::nested(const nlohmann::json& element, const std::string& field_path) const {
  return JsonReader(element, m_file, field_path);
}

JsonReader JsonReader::object(const std::string& key) {
  const auto& v = require(key);
  if (!v.is_object()) fail(key, "expected an object, got " + type_name(v));
  return nested(v, field(key));
}

std::optional<JsonReader> JsonReader::optional_object(const std::string& key) {
  if (!has(key)) return std::nullopt;
  return object(key);
}

std::vector<JsonReader> JsonReader::objects(const std::string& key) {
  const auto& v = require(key);
  if (!v.is_array()) fail(key, "expected an array of objects, got " + type_name(v));
  std::vector<JsonReader> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string item = field(key) + "[" + std::to_string(i) + "]";
    if (!v[i].is_object()) {
      throw InputError(m_file, item, "expected an object, got " + type_name(v[i]));
    }
    out.push_back(nested(v[i], item));
  }
  return out;
}

void JsonReader::finish() const {
  for (const auto& [key, value] : m_value.items()) {
    if (!m_consumed.count(key)) fail(key, "unknown key (is it a typo?)");
  }
}

}  // namespace softdrone
