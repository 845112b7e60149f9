#pragma once
// Typed, validating reads from a JSON document. Every failed read adds an issue ("expected X,
// found Y" at the value's pointer) and returns nullopt, so a parser keeps walking and reports all
// problems of a file at once. Shared by the recipe and rig config parsers.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/json_error.hpp"

namespace tr::config {

// A closed/open interval for numbers; describe() gives the words used in messages.
struct Range {
  std::optional<double> min, max;
  bool min_exclusive = false, max_exclusive = false;

  static Range any() { return {}; }
  static Range at_least(double lo) { return {lo, std::nullopt, false, false}; }
  static Range above(double lo) { return {lo, std::nullopt, true, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range above_upto(double lo, double hi) { return {lo, hi, true, false}; }

  bool contains(double v) const;
  std::string describe(bool integer) const;  // "a number > 0 and ≤ 1000", "an integer ≥ 2 and ≤ 100000"
};

std::string format_number(double v);  // shortest round-trip-ish text: 9.7, 100000, 0.06
std::string format_address(uint8_t address);  // "0x68"

enum class Need { optional, required };

// Value readers: `j` is the value, `pointer` its location.
std::optional<double> read_number(const nlohmann::json& j, const std::string& pointer, Issues& issues,
                                  const Range& range);
std::optional<int64_t> read_integer(const nlohmann::json& j, const std::string& pointer, Issues& issues,
                                    const Range& range);
std::optional<uint64_t> read_unsigned(const nlohmann::json& j, const std::string& pointer, Issues& issues);
std::optional<bool> read_bool(const nlohmann::json& j, const std::string& pointer, Issues& issues);
// A name used in file names, CSV columns and /dev paths: 1 to 64 of [A-Za-z0-9_.-]. ECMAScript, for
// std::regex and JSON Schema alike; the end is "no character follows", since `$` in some schema
// validators also matches before a final newline.
inline constexpr const char* kNamePattern = "^[A-Za-z0-9_.-]{1,64}(?![\\s\\S])";
std::optional<std::string> read_name(const nlohmann::json& j, const std::string& pointer, Issues& issues);
std::optional<std::string> read_string(const nlohmann::json& j, const std::string& pointer, Issues& issues);
// One of `options`; returns its index.
std::optional<std::size_t> read_choice(const nlohmann::json& j, const std::string& pointer, Issues& issues,
                                       const std::vector<std::string>& options);
std::optional<std::array<double, 3>> read_vec3(const nlohmann::json& j, const std::string& pointer,
                                               Issues& issues, const Range& element_range);
// 7-bit I2C address 0x03..0x77, as "0x68" or 104.
std::optional<uint8_t> read_i2c_address(const nlohmann::json& j, const std::string& pointer, Issues& issues);
// A byte 0..255, as "0x71" or 113.
std::optional<uint8_t> read_byte(const nlohmann::json& j, const std::string& pointer, Issues& issues);

// An object being read. The constructor reports a non-object, and every key not in `known` as
// unknown (with a did-you-mean); getters report missing required keys.
class ObjectReader {
 public:
  // Keeps a reference to `j`: it must outlive the reader (temporaries are refused).
  // Keys in `tolerated` are neither read nor reported (the caller reports them its own way).
  ObjectReader(const nlohmann::json& j, std::string pointer, Issues& issues, std::vector<std::string> known,
               const std::vector<std::string>& tolerated = {});
  ObjectReader(const nlohmann::json&& j, std::string pointer, Issues& issues, std::vector<std::string> known,
               const std::vector<std::string>& tolerated = {}) = delete;

  bool is_object() const noexcept { return is_object_; }
  const std::string& pointer() const noexcept { return pointer_; }
  std::string child(std::string_view key) const { return pointer_append(pointer_, key); }
  Issues& issues() const noexcept { return issues_; }

  // The value at key, or nullptr. With Need::required a missing key is reported with `expected`.
  const nlohmann::json* get(std::string_view key, Need need = Need::optional, std::string_view expected = {}) const;

  std::optional<double> number(std::string_view key, const Range& r, Need need = Need::optional) const;
  std::optional<int64_t> integer(std::string_view key, const Range& r, Need need = Need::optional) const;
  std::optional<bool> boolean(std::string_view key, Need need = Need::optional) const;
  std::optional<std::string> name(std::string_view key, Need need = Need::optional) const;
  std::optional<std::string> string(std::string_view key, Need need = Need::optional) const;
  std::optional<std::size_t> choice(std::string_view key, const std::vector<std::string>& options,
                                    Need need = Need::optional) const;
  std::optional<std::array<double, 3>> vec3(std::string_view key, const Range& r, Need need = Need::optional) const;
  std::optional<uint8_t> i2c_address(std::string_view key, Need need = Need::optional) const;

 private:
  const nlohmann::json& j_;
  std::string pointer_;
  Issues& issues_;
  bool is_object_;
};

// "\"a\", \"b\" or \"c\""
std::string quoted_list(const std::vector<std::string>& options);

}  // namespace tr::config

namespace tr::config {
// Reads and parses a JSON file. A missing or unreadable file, one that is not a regular file or is
// larger than kMaxJsonFileBytes, invalid JSON (with line and column), a number beyond a double's
// range, nesting deeper than kMaxJsonDepth, and duplicate keys (with their pointer) are a
// ConfigError naming `path`.
nlohmann::json load_json_file(const std::string& path);
// The same checks on text already in memory; `name` is what messages call it.
nlohmann::json parse_json_text(std::string_view text, const std::string& name);
}  // namespace tr::config
