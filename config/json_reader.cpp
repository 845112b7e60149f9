#include "config/json_reader.hpp"

#include "config/input_file.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <limits>
#include <regex>

namespace tr::config {

using nlohmann::json;

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min && (min_exclusive ? !(v > *min) : !(v >= *min))) return false;
  if (max && (max_exclusive ? !(v < *max) : !(v <= *max))) return false;
  return true;
}

std::string Range::describe(bool integer) const {
  std::string s = integer ? "an integer" : "a number";
  if (min) s += (min_exclusive ? " > " : " ≥ ") + format_number(*min);
  if (min && max) s += " and";
  if (max) s += (max_exclusive ? " < " : " ≤ ") + format_number(*max);
  return s;
}

std::string format_number(double v) {
  char buf[32];
  if (std::isfinite(v) && std::floor(v) == v && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string format_address(uint8_t address) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", address);
  return buf;
}

std::string quoted_list(const std::vector<std::string>& options) {
  std::string s;
  for (std::size_t i = 0; i < options.size(); ++i) {
    if (i > 0) s += (i + 1 == options.size()) ? " or " : ", ";
    s += '"' + options[i] + '"';
  }
  return s;
}

namespace {

// JSON Schema's notion of integer: a number with no fractional part (so 500.0 counts).
std::optional<double> as_integral(const json& j) {
  if (j.is_number_integer()) return j.get<double>();
  if (j.is_number_float()) {
    double d = j.get<double>();
    if (std::isfinite(d) && std::floor(d) == d) return d;
  }
  return std::nullopt;
}

std::optional<long> parse_hex(const std::string& s) {
  if (s.size() < 3 || s.size() > 4 || s[0] != '0' || (s[1] != 'x' && s[1] != 'X')) return std::nullopt;
  long v = 0;
  for (std::size_t i = 2; i < s.size(); ++i) {
    char c = s[i];
    int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : (c >= 'A' && c <= 'F') ? c - 'A' + 10 : -1;
    if (d < 0) return std::nullopt;
    v = v * 16 + d;
  }
  return v;
}

std::optional<uint8_t> read_hex_or_int(const json& j, const std::string& pointer, Issues& issues, long lo,
                                       long hi, std::string_view what) {
  std::optional<long> v;
  if (j.is_string()) {
    v = parse_hex(j.get<std::string>());
  } else if (auto d = as_integral(j)) {
    if (*d >= -1e9 && *d <= 1e9) v = static_cast<long>(*d);
  }
  if (!v || *v < lo || *v > hi) {
    issues.expected(pointer, what, j);
    return std::nullopt;
  }
  return static_cast<uint8_t>(*v);
}

}  // namespace

std::optional<double> read_number(const json& j, const std::string& pointer, Issues& issues, const Range& range) {
  if (!j.is_number() || !range.contains(j.get<double>())) {
    issues.expected(pointer, range.describe(false), j);
    return std::nullopt;
  }
  return j.get<double>();
}

std::optional<int64_t> read_integer(const json& j, const std::string& pointer, Issues& issues, const Range& range) {
  auto d = as_integral(j);
  if (!d || !range.contains(*d) || std::abs(*d) > 9.0e15) {
    issues.expected(pointer, range.describe(true), j);
    return std::nullopt;
  }
  return static_cast<int64_t>(*d);
}

std::optional<uint64_t> read_unsigned(const json& j, const std::string& pointer, Issues& issues) {
  if (j.is_number_unsigned()) return j.get<uint64_t>();
  if (j.is_number_integer() && j.get<int64_t>() >= 0) return static_cast<uint64_t>(j.get<int64_t>());
  auto d = as_integral(j);
  if (d && *d >= 0 && *d <= 9007199254740992.0) return static_cast<uint64_t>(*d);
  issues.expected(pointer, "an unsigned integer", j);
  return std::nullopt;
}

std::optional<bool> read_bool(const json& j, const std::string& pointer, Issues& issues) {
  if (!j.is_boolean()) {
    issues.expected(pointer, "true or false", j);
    return std::nullopt;
  }
  return j.get<bool>();
}

std::optional<std::string> read_string(const json& j, const std::string& pointer, Issues& issues) {
  if (!j.is_string()) {
    issues.expected(pointer, "a string", j);
    return std::nullopt;
  }
  return j.get<std::string>();
}

std::optional<std::string> read_name(const json& j, const std::string& pointer, Issues& issues) {
  static const std::regex name(kNamePattern);
  if (!j.is_string() || !std::regex_search(j.get_ref<const std::string&>(), name)) {
    issues.expected(pointer, "a name of 1 to 64 letters, digits, '_', '-' or '.'", j);
    return std::nullopt;
  }
  return j.get<std::string>();
}

std::optional<std::size_t> read_choice(const json& j, const std::string& pointer, Issues& issues,
                                       const std::vector<std::string>& options) {
  if (j.is_string()) {
    for (std::size_t i = 0; i < options.size(); ++i)
      if (j.get_ref<const std::string&>() == options[i]) return i;
  }
  std::string msg = "expected " + quoted_list(options) + ", found " + describe_found(j);
  if (j.is_string())
    if (auto near = closest_match(j.get_ref<const std::string&>(), options)) msg += "; did you mean \"" + *near + "\"?";
  issues.add(pointer, msg);
  return std::nullopt;
}

std::optional<std::array<double, 3>> read_vec3(const json& j, const std::string& pointer, Issues& issues,
                                               const Range& element_range) {
  if (!j.is_array() || j.size() != 3) {
    issues.expected(pointer, "an array [x, y, z] of 3 numbers", j);
    return std::nullopt;
  }
  std::array<double, 3> v{};
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    if (auto x = read_number(j[i], pointer_append(pointer, i), issues, element_range))
      v[i] = *x;
    else
      ok = false;
  }
  if (!ok) return std::nullopt;
  return v;
}

std::optional<uint8_t> read_i2c_address(const json& j, const std::string& pointer, Issues& issues) {
  return read_hex_or_int(j, pointer, issues, 0x03, 0x77,
                         "a 7-bit I2C address 0x03..0x77 written as \"0x68\" or 104");
}

std::optional<uint8_t> read_byte(const json& j, const std::string& pointer, Issues& issues) {
  return read_hex_or_int(j, pointer, issues, 0, 255, "a byte 0..255 written as \"0x71\" or 113");
}

ObjectReader::ObjectReader(const json& j, std::string pointer, Issues& issues, std::vector<std::string> known,
                           const std::vector<std::string>& tolerated)
    : j_(j), pointer_(std::move(pointer)), issues_(issues), is_object_(j.is_object()) {
  if (!is_object_) {
    issues_.expected(pointer_, "an object", j);
    return;
  }
  for (const auto& [key, value] : j_.items()) {
    bool is_known = false;
    for (const auto& k : known) is_known = is_known || k == key;
    for (const auto& k : tolerated) is_known = is_known || k == key;
    if (is_known) continue;
    std::string msg = "unknown key";
    if (auto near = closest_match(key, known)) msg += "; did you mean \"" + *near + "\"?";
    else msg += "; expected one of " + quoted_list(known);
    issues_.add(pointer_append(pointer_, key), msg);
  }
}

const json* ObjectReader::get(std::string_view key, Need need, std::string_view expected) const {
  if (!is_object_) return nullptr;
  auto it = j_.find(key);
  if (it != j_.end()) return &*it;
  if (need == Need::required) {
    std::string msg = "required key missing";
    if (!expected.empty()) msg += "; expected " + std::string(expected);
    issues_.add(child(key), msg);
  }
  return nullptr;
}

std::optional<double> ObjectReader::number(std::string_view key, const Range& r, Need need) const {
  const json* v = get(key, need, r.describe(false));
  return v ? read_number(*v, child(key), issues_, r) : std::nullopt;
}

std::optional<int64_t> ObjectReader::integer(std::string_view key, const Range& r, Need need) const {
  const json* v = get(key, need, r.describe(true));
  return v ? read_integer(*v, child(key), issues_, r) : std::nullopt;
}

std::optional<bool> ObjectReader::boolean(std::string_view key, Need need) const {
  const json* v = get(key, need, "true or false");
  return v ? read_bool(*v, child(key), issues_) : std::nullopt;
}

std::optional<std::string> ObjectReader::name(std::string_view key, Need need) const {
  const json* v = get(key, need, "a name");
  return v ? read_name(*v, child(key), issues_) : std::nullopt;
}

std::optional<std::string> ObjectReader::string(std::string_view key, Need need) const {
  const json* v = get(key, need, "a string");
  return v ? read_string(*v, child(key), issues_) : std::nullopt;
}

std::optional<std::size_t> ObjectReader::choice(std::string_view key, const std::vector<std::string>& options,
                                                Need need) const {
  const json* v = get(key, need, quoted_list(options));
  return v ? read_choice(*v, child(key), issues_, options) : std::nullopt;
}

std::optional<std::array<double, 3>> ObjectReader::vec3(std::string_view key, const Range& r, Need need) const {
  const json* v = get(key, need, "an array [x, y, z] of 3 numbers");
  return v ? read_vec3(*v, child(key), issues_, r) : std::nullopt;
}

std::optional<uint8_t> ObjectReader::i2c_address(std::string_view key, Need need) const {
  const json* v = get(key, need, "a 7-bit I2C address such as \"0x68\"");
  return v ? read_i2c_address(*v, child(key), issues_) : std::nullopt;
}

namespace {
// Tracks the path while nlohmann parses, to report duplicate keys (JSON allows them; the parser
// would silently keep the last one, hiding a copy-paste mistake).
struct PathFrame {
  bool is_object = true;
  std::set<std::string> keys;
  std::string key;
  std::size_t index = 0;
};
std::string frames_pointer(const std::vector<PathFrame>& frames) {
  std::string p;
  for (const auto& f : frames) p = f.is_object ? pointer_append(p, f.key) : pointer_append(p, f.index);
  return p;
}
}  // namespace

nlohmann::json parse_json_text(std::string_view text, const std::string& name) {
  Issues issues(name);
  std::vector<PathFrame> frames;
  auto element_done = [&frames] {
    if (!frames.empty() && !frames.back().is_object) ++frames.back().index;
  };
  struct TooDeep {};
  json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        // Refused while parsing: what nlohmann has built so far is only kMaxJsonDepth deep, so
        // nothing after this (a copy, a recursive walk, a dump) can run out of stack.
        if (frames.size() >= static_cast<std::size_t>(kMaxJsonDepth)) throw TooDeep{};
        frames.push_back({event == json::parse_event_t::object_start, {}, {}, 0});
        break;
      case json::parse_event_t::key: {
        auto& f = frames.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second) issues.add(frames_pointer(frames), "duplicate key (the JSON holds it twice)");
        break;
      }
      case json::parse_event_t::value: element_done(); break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!frames.empty()) frames.pop_back();
        element_done();
        break;
    }
    return true;
  };
  json j;
  try {
    j = json::parse(text.begin(), text.end(), cb);
  } catch (const TooDeep&) {
    issues = Issues(name);  // the duplicate keys found on the way do not matter any more
    issues.add(frames_pointer(frames), "nested more than " + std::to_string(kMaxJsonDepth) +
                                           " levels deep (a recipe or rig config needs a handful)");
  } catch (const json::out_of_range& e) {
    // nlohmann throws 406 for a number beyond a double's range (1e400); the frames still point at
    // the value being read.
    std::string what = e.what();
    if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    issues.add(frames_pointer(frames), "a number out of a double's range (" + elide(what, 80) + ")");
  } catch (const json::parse_error& e) {
    // e.byte is 1-based; turn it into line:column for editors.
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') { ++line; col = 1; } else { ++col; }
    }
    std::string what = e.what();
    if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    if (auto pos = what.find(": "); pos != std::string::npos && what.rfind("parse error", 0) == 0)
      what = what.substr(pos + 2);
    issues.add("", "not valid JSON at line " + std::to_string(line) + ", column " + std::to_string(col) + ": " +
                       elide(what, 160));
  }
  issues.throw_if_any();
  return j;
}

nlohmann::json load_json_file(const std::string& path) {
  std::string text;
  try {
    text = read_input_file(path, kMaxJsonFileBytes);
  } catch (const InputFileError& e) {
    Issues issues(path);
    std::string why = e.what();
    if (why.rfind(path + ": ", 0) == 0) why = why.substr(path.size() + 2);
    issues.add("", why);
    issues.throw_if_any();
  }
  return parse_json_text(text, path);
}

}  // namespace tr::config
