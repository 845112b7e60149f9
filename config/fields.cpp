#include "config/fields.hpp"

#include <algorithm>
#include <regex>
#include <stdexcept>

namespace tr::config {

using nlohmann::json;

std::vector<std::string> Table::keys() const {
  std::vector<std::string> out;
  for (const auto& f : fields) out.push_back(f.key);
  return out;
}

const Field& Table::at(std::string_view key) const {
  for (const auto& f : fields)
    if (f.key == key) return f;
  throw std::out_of_range("config table " + name + " has no key " + std::string(key));
}

namespace {
constexpr const char* kCross3Expected = "a 3×3 array [[0, xy, xz], [yx, 0, yz], [zx, zy, 0]] of numbers";
}  // namespace

std::string missing_expected(const Field& f) {
  switch (f.type) {
    case Type::number: return f.range.describe(false);
    case Type::integer: return f.range.describe(true);
    case Type::unsigned_integer: return "an unsigned integer";
    case Type::boolean: return "true or false";
    case Type::name: return "a name";
    case Type::string: return "a string";
    case Type::choice: return quoted_list(f.choices);
    case Type::vec3: return "an array [x, y, z] of 3 numbers";
    case Type::cross3: return kCross3Expected;
    case Type::i2c_address: return "a 7-bit I2C address such as \"0x68\"";
    case Type::byte: return "a byte such as \"0x71\"";
    case Type::object:
    case Type::array:
    case Type::map: return f.expected;
  }
  return {};
}

namespace {
template <class T>
std::optional<json> as_json(const std::optional<T>& v) {
  if (v) return json(*v);
  return std::nullopt;
}
}  // namespace

std::optional<json> read_value(const json& j, const std::string& pointer, Issues& issues, const Field& f) {
  switch (f.type) {
    case Type::number: return as_json(read_number(j, pointer, issues, f.range));
    case Type::integer: {
      auto v = read_integer(j, pointer, issues, f.range);
      if (!v) return std::nullopt;
      if (!f.values.empty() && std::find(f.values.begin(), f.values.end(), static_cast<double>(*v)) == f.values.end()) {
        issues.expected(pointer, f.expected, j);
        return std::nullopt;
      }
      return *v;
    }
    case Type::unsigned_integer: return as_json(read_unsigned(j, pointer, issues));
    case Type::boolean: return as_json(read_bool(j, pointer, issues));
    case Type::name: return as_json(read_name(j, pointer, issues));
    case Type::string: {
      auto v = read_string(j, pointer, issues);
      if (!v) return std::nullopt;
      const bool too_short = v->size() < f.min_length;
      const bool mismatch = !f.pattern.empty() && !std::regex_search(*v, std::regex(f.pattern));
      if (too_short || mismatch) {
        issues.expected(pointer, f.expected, j);
        return std::nullopt;
      }
      return *v;
    }
    case Type::choice: {
      auto v = read_choice(j, pointer, issues, f.choices);
      return v ? std::optional<json>(f.choices[*v]) : std::nullopt;
    }
    case Type::vec3: return as_json(read_vec3(j, pointer, issues, f.range));
    case Type::cross3: {
      if (!j.is_array() || j.size() != 3 || !std::all_of(j.begin(), j.end(), [](const json& r) {
            return r.is_array() && r.size() == 3;
          })) {
        issues.expected(pointer, kCross3Expected, j);
        return std::nullopt;
      }
      bool ok = true;
      for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t k = 0; k < 3; ++k) {
          const std::string at = pointer_append(pointer_append(pointer, i), k);
          if (i == k) {
            if (!j[i][k].is_number() || j[i][k].get<double>() != 0) {
              issues.expected(at, "0 (the diagonal: an axis's own sensitivity is scale_factor)", j[i][k]);
              ok = false;
            }
          } else if (!read_number(j[i][k], at, issues, f.range)) {
            ok = false;
          }
        }
      return ok ? std::optional<json>(j) : std::nullopt;
    }
    case Type::i2c_address: return as_json(read_i2c_address(j, pointer, issues));
    case Type::byte: return as_json(read_byte(j, pointer, issues));
    case Type::object:
    case Type::array:
    case Type::map:
      return j;  // structure is checked by whoever reads it
  }
  return std::nullopt;
}

std::optional<json> read_field(const ObjectReader& r, const Field& f, std::optional<Need> need) {
  const Need n = need.value_or(f.required ? Need::required : Need::optional);
  const json* v = r.get(f.key, n, missing_expected(f));
  if (!v) return std::nullopt;
  return read_value(*v, r.child(f.key), r.issues(), f);
}

std::vector<std::string> read_fields(const ObjectReader& r, const Table& t, void* obj,
                                     std::initializer_list<Custom> custom) {
  std::vector<std::string> failed;
  if (!r.is_object()) return failed;
  for (const Field& f : t.fields) {
    const Custom* c = nullptr;
    for (const auto& cu : custom)
      if (cu.key == f.key) c = &cu;
    const Need need = (c && c->need) ? *c->need : (f.required ? Need::required : Need::optional);
    const json* v = r.get(f.key, need, missing_expected(f));
    if (!v) {
      if (need == Need::required) failed.push_back(f.key);
      continue;
    }
    if (c) {
      c->read(*v, r.child(f.key));
    } else if (f.type == Type::object && f.member && f.table) {
      ObjectReader nested(*v, r.child(f.key), r.issues(), f.table->keys());
      if (!nested.is_object() || !read_fields(nested, *f.table, f.member(obj)).empty()) failed.push_back(f.key);
    } else if (auto value = read_value(*v, r.child(f.key), r.issues(), f)) {
      if (f.assign) f.assign(obj, *value);
    } else {
      failed.push_back(f.key);
    }
  }
  return failed;
}

void for_each_object(const json& arr, const std::string& pointer, Issues& issues, const Field& f,
                     std::string_view not_array, const std::function<void(std::size_t, const ObjectReader&)>& each) {
  if (!arr.is_array() || arr.size() < f.min_items) {
    issues.expected(pointer, not_array, arr);
    return;
  }
  for (std::size_t i = 0; i < arr.size(); ++i) {
    ObjectReader r(arr[i], pointer_append(pointer, i), issues, f.table->keys());
    if (r.is_object()) each(i, r);
  }
}

}  // namespace tr::config
