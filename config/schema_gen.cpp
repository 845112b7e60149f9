#include "config/schema_gen.hpp"

#include <algorithm>
#include <cmath>

#include "config/recipe_fields.hpp"
#include "config/rig_fields.hpp"

namespace tr::config {

using nlohmann::json;
using ojson = nlohmann::ordered_json;

namespace {

constexpr const char* kDraft = "https://json-schema.org/draft/2020-12/schema";

// Whole numbers as integers, so 2 is written "2", not "2.0".
ojson number(double v) {
  if (std::floor(v) == v && std::abs(v) < 9e15) return static_cast<int64_t>(v);
  return v;
}

ojson normalized(const json& j) {
  if (j.is_number()) return number(j.get<double>());
  if (j.is_array()) {
    ojson out = ojson::array();
    for (const auto& e : j) out.push_back(normalized(e));
    return out;
  }
  return ojson::parse(j.dump());
}

void add_bounds(ojson& s, const Range& r) {
  if (r.min) s[r.min_exclusive ? "exclusiveMinimum" : "minimum"] = number(*r.min);
  if (r.max) s[r.max_exclusive ? "exclusiveMaximum" : "maximum"] = number(*r.max);
}

ojson numbers_schema(const Range& r) {
  ojson s{{"type", "number"}};
  add_bounds(s, r);
  return s;
}

class Generator {
 public:
  ojson defs = ojson::object();

  ojson ref(const std::string& name) { return ojson{{"$ref", "#/$defs/" + name}}; }

  ojson object(const Table& t, const std::vector<std::string>& skip = {}) {
    ojson s{{"description", t.description}, {"type", "object"}, {"additionalProperties", false}};
    ojson required = ojson::array(), props = ojson::object();
    for (const Field& f : t.fields) {
      if (std::find(skip.begin(), skip.end(), f.key) != skip.end()) continue;
      if (f.required) required.push_back(f.key);
      props[f.key] = field(t, f);
    }
    if (!required.empty()) s["required"] = required;
    s["properties"] = props;
    return s;
  }

  ojson def(const Table& t) {
    if (!defs.contains(t.name)) {
      ojson o = object(t);
      defs[t.name] = o;
    }
    return ref(t.name);
  }

  ojson value(const Field& f) {
    switch (f.type) {
      case Type::number: return numbers_schema(f.range);
      case Type::integer: {
        if (!f.values.empty()) {
          ojson e = ojson::array();
          for (double v : f.values) e.push_back(number(v));
          return ojson{{"enum", e}};
        }
        ojson s{{"type", "integer"}};
        add_bounds(s, f.range);
        return s;
      }
      case Type::unsigned_integer: return ojson{{"type", "integer"}, {"minimum", 0}};
      case Type::boolean: return ojson{{"type", "boolean"}};
      case Type::name: return ojson{{"type", "string"}, {"pattern", kNamePattern}};
      case Type::string: {
        ojson s{{"type", "string"}};
        if (!f.pattern.empty()) s["pattern"] = f.pattern;
        if (f.min_length) s["minLength"] = f.min_length;
        return s;
      }
      case Type::choice: return ojson{{"enum", f.choices}};
      case Type::vec3:
        return ojson{{"type", "array"}, {"minItems", 3}, {"maxItems", 3}, {"items", numbers_schema(f.range)}};
      case Type::cross3: {
        // Rows [0, xy, xz], [yx, 0, yz], [zx, zy, 0]: the diagonal is 0, the rest within the range.
        auto row = [&](int zero) {
          ojson items = ojson::array();
          for (int k = 0; k < 3; ++k) items.push_back(k == zero ? ojson{{"const", 0}} : numbers_schema(f.range));
          return ojson{{"type", "array"}, {"prefixItems", items}, {"minItems", 3}, {"maxItems", 3}};
        };
        return ojson{{"type", "array"}, {"prefixItems", {row(0), row(1), row(2)}}, {"minItems", 3}, {"maxItems", 3}};
      }
      case Type::i2c_address:
        defs["i2c_address"] = ojson{
            {"description", "7-bit I2C address 0x03..0x77, as a hex string \"0x68\" or an integer 104."},
            {"oneOf",
             {ojson{{"type", "integer"}, {"minimum", 3}, {"maximum", 119}},
              ojson{{"type", "string"}, {"pattern", "^0[xX](0?[3-9a-fA-F]|[1-6][0-9a-fA-F]|7[0-7])$"}}}}};
        return ref("i2c_address");
      case Type::byte:
        return ojson{{"oneOf",
                      {ojson{{"type", "integer"}, {"minimum", 0}, {"maximum", 255}},
                       ojson{{"type", "string"}, {"pattern", "^0[xX][0-9a-fA-F]{1,2}$"}}}}};
      case Type::object: return def(*f.table);
      case Type::array: {
        ojson s{{"type", "array"}};
        if (f.min_items) s["minItems"] = f.min_items;
        if (f.max_items) s["maxItems"] = f.max_items;
        s["items"] = f.table ? def(*f.table) : numbers_schema(f.range);
        return s;
      }
      case Type::map:
        return ojson{{"type", "object"},
                     {"propertyNames", ojson{{"type", "string"}, {"pattern", kNamePattern}}},
                     {"additionalProperties", ojson{{"type", "string"}, {"pattern", f.pattern}}}};
    }
    return ojson::object();
  }

  ojson field(const Table& t, const Field& f) {
    ojson s{{"description", f.description}};
    s.update(value(f));
    if (!f.required && f.default_text.empty() && t.default_of) {
      const json d = t.default_of(f);
      if (!d.is_null()) s["default"] = normalized(d);
    }
    return s;
  }
};

ojson document(const std::string& file, const std::string& title, const Table& t) {
  return ojson{{"$schema", kDraft},
               {"$id", "https://tumblerig.example/schemas/" + file},
               {"title", title},
               {"description", t.description}};
}

}  // namespace

ojson recipe_schema() {
  Generator g;
  ojson s = document("recipe.schema.json", "tumblerig test recipe", recipe_table());
  s.update(g.object(recipe_table()));
  // g_local: exactly one of the recipe's own figure and a site to compute it from (the parser says so too).
  s["oneOf"] = ojson::parse(R"([
    {"required": ["gravity_mps2"], "not": {"required": ["site"]}},
    {"required": ["site"], "not": {"anyOf": [{"required": ["gravity_mps2"]}, {"required": ["gravity_u_mps2"]}]}}
  ])");
  s["$defs"] = g.defs;
  return s;
}

ojson rig_schema() {
  Generator g;
  const Table& t = rig_table();
  ojson s = document("rig.schema.json", "tumblerig rig config", t);
  s["oneOf"] = {g.ref("sim_rig"), g.ref("linux_rig")};
  const ojson flip_rule{
      {"description", "changeover \"flip_axis\" requires a flip axis."},
      {"if",
       {{"required", {"changeover"}},
        {"properties", {{"changeover", {{"description", "Condition: changeover is flip_axis."}, {"const", "flip_axis"}}}}}}},
      {"then", {{"required", {"flip"}}}}};
  for (const std::string kind : {"sim", "linux"}) {
    std::vector<std::string> skip;
    for (const Field& f : t.fields)
      if (!f.only_kind.empty() && f.only_kind != kind) skip.push_back(f.key);
    ojson k = g.object(t, skip);
    k["description"] = kind == "sim" ? "A simulated rig." : "A real station on Linux (libgpiod GPIO lines, /dev/i2c-* buses).";
    k["properties"]["kind"] = {{"description", "Rig kind."}, {"const", kind}};
    if (kind == "linux") {
      k["required"] = {"kind", "station", "table"};
      for (const char* axis : {"table", "flip"}) k["properties"][axis].update(g.ref("axis_linux"));
    }
    k["allOf"] = {flip_rule};
    g.defs[kind + "_rig"] = k;
  }
  g.defs["axis_linux"] = {{"description", "A stepper axis driving real pins: step, dir and enable are required."},
                          {"allOf", {g.ref("axis")}},
                          {"required", {"step", "dir", "enable"}}};
  g.defs["line"]["anyOf"] = {{{"required", {"offset"}}}, {{"required", {"name"}}}};
  s["$defs"] = g.defs;
  return s;
}

}  // namespace tr::config
