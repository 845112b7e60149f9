#pragma once
// A config object is described once, as a table of its keys. The reader (read_fields below), the
// JSON Schemas (schema_gen.hpp) and the README key reference (key_reference.hpp) are all made from
// these tables, so a key, its type, unit, range, default and description cannot drift apart.
// The tables themselves: recipe_fields.hpp and rig_fields.hpp.
#include <functional>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/json_reader.hpp"

namespace tr::config {

enum class Type {
  number,
  integer,
  unsigned_integer,
  boolean,
  name,    // [A-Za-z0-9_.-]{1,64} (kNamePattern)
  string,  // optionally with `pattern` or `min_length`
  choice,  // one of `choices`
  vec3,    // [x, y, z], each within `range`
  cross3,  // [[0, xy, xz], [yx, 0, yz], [zx, zy, 0]]: off-diagonals within `range`, diagonal 0
  i2c_address,
  byte,
  object,  // `table` describes it
  array,   // of `table` objects, or of numbers within `range` when `table` is null
  map,     // object of name -> string matching `pattern` (bus name -> device node)
};

struct Table;

struct Field {
  std::string key;
  Type type = Type::number;
  std::string unit;                  // "m/s²", "Hz", "deg": README only (the key's suffix says it too)
  Range range;                       // number, integer, vec3 elements, array-of-number elements
  std::vector<double> values;        // integer: the only values allowed (checked after `range`)
  std::vector<std::string> choices;  // choice: filled from the enum's spellings by field()
  std::string pattern;               // string/map values: ECMAScript regex applied by parser and schema
  std::size_t min_length = 0;        // string
  std::string expected;              // message for values/pattern/min_length misses; object/array: when missing
  bool required = false;
  std::string default_text;          // a default the struct cannot show (computed elsewhere)
  std::string description;
  const Table* table = nullptr;      // object / array items
  std::size_t min_items = 0, max_items = 0;  // array
  std::string only_kind;             // rig config: the key exists for this kind only

  // Set by field(): store a validated value in the struct, read the struct's default back for docs,
  // or reach a nested object member.
  std::function<void(void*, const nlohmann::json&)> assign;
  std::function<nlohmann::json(const void*)> get;
  std::function<void*(void*)> member;
};

struct Table {
  std::string name;  // $defs name in the schema
  std::string description;
  std::vector<Field> fields;
  // Default-constructed owner object, for the defaults shown in schema and README (null: none).
  std::function<nlohmann::json(const Field&)> default_of;

  std::vector<std::string> keys() const;
  const Field& at(std::string_view key) const;  // throws std::out_of_range for a key not in the table
};

// The choices of an enum, in its spelling order.
template <class E>
std::vector<std::string> choices_of() {
  std::vector<std::string> out;
  for (const auto& s : spellings(E{})) out.emplace_back(s.text);
  return out;
}

namespace detail {
template <class T> struct is_optional : std::false_type {};
template <class T> struct is_optional<std::optional<T>> : std::true_type { using type = T; };

template <class M>
void store(M& m, const nlohmann::json& v) {
  if constexpr (is_optional<M>::value) {
    typename is_optional<M>::type inner{};
    store(inner, v);
    m = inner;
  } else if constexpr (std::is_enum_v<M>) {
    for (const auto& s : spellings(M{}))
      if (v.get_ref<const std::string&>() == s.text) m = s.value;
  } else {
    m = v.get<M>();
  }
}

template <class M>
nlohmann::json load(const M& m) {
  if constexpr (is_optional<M>::value) {
    return m ? load(*m) : nlohmann::json();
  } else if constexpr (std::is_enum_v<M>) {
    for (const auto& s : spellings(M{}))
      if (s.value == m) return s.text;
    return nullptr;
  } else {
    return m;
  }
}

template <class M> struct enum_of { using type = M; };
template <class M> struct enum_of<std::optional<M>> { using type = M; };
}  // namespace detail

// A field stored in `member` of T (enum members get their choices from the enum's spellings).
template <class T, class M>
Field field(M T::*m, Field f) {
  using E = typename detail::enum_of<M>::type;
  if constexpr (std::is_enum_v<E>) f.choices = choices_of<E>();
  f.assign = [m](void* obj, const nlohmann::json& v) { detail::store(static_cast<T*>(obj)->*m, v); };
  f.get = [m](const void* obj) { return detail::load(static_cast<const T*>(obj)->*m); };
  return f;
}

// A field stored in `inner` of the struct at `outer` of T (rig config: top-level sim keys).
template <class T, class O, class M>
Field field(O T::*outer, M O::*inner, Field f) {
  f = field(inner, std::move(f));
  auto assign = f.assign;
  auto get = f.get;
  f.assign = [outer, assign](void* obj, const nlohmann::json& v) { assign(&(static_cast<T*>(obj)->*outer), v); };
  f.get = [outer, get](const void* obj) { return get(&(static_cast<const T*>(obj)->*outer)); };
  return f;
}

// An object field read into `member` of T with its own table.
template <class T, class M>
Field object_field(M T::*m, Field f) {
  f.type = Type::object;
  f.member = [m](void* obj) -> void* { return &(static_cast<T*>(obj)->*m); };
  return f;
}

template <class T>
std::function<nlohmann::json(const Field&)> defaults_from() {
  return [](const Field& f) {
    static const T fresh{};
    return f.get ? f.get(&fresh) : nlohmann::json();
  };
}

// What a missing required key is reported as expecting.
std::string missing_expected(const Field& f);

// Validates one present value against its field; the validated value (choices as their text,
// addresses as integers) or nullopt with an issue added.
std::optional<nlohmann::json> read_value(const nlohmann::json& j, const std::string& pointer, Issues& issues,
                                         const Field& f);

// The value of `f` in `r`: nullopt when absent (reported when required or need says so) or invalid.
std::optional<nlohmann::json> read_field(const ObjectReader& r, const Field& f, std::optional<Need> need = {});

// A key read by the parser's own code (arrays, cross-checked objects) at its place in the table
// order, so issues come out in the order of the document's description. `need` overrides the
// table's `required` where it depends on context (a linux rig's lines).
struct Custom {
  std::string_view key;
  std::function<void(const nlohmann::json& value, const std::string& pointer)> read;
  std::optional<Need> need = {};
};

// Reads every field of `t` from `r` in table order into `obj` (whose type the table binds to):
// bound scalars are validated and assigned, bound objects recurse, `custom` keys go to their
// reader. Returns the keys that were missing-but-required or invalid.
std::vector<std::string> read_fields(const ObjectReader& r, const Table& t, void* obj,
                                     std::initializer_list<Custom> custom = {});

// The elements of array field `f` at `pointer`, each read as an object of f.table: `each` gets the
// index and a reader for every element that is an object (the reader reports the others). Fewer
// than f.min_items elements, or no array, is reported as "expected <not_array>".
void for_each_object(const nlohmann::json& arr, const std::string& pointer, Issues& issues, const Field& f,
                     std::string_view not_array, const std::function<void(std::size_t, const ObjectReader&)>& each);

}  // namespace tr::config
