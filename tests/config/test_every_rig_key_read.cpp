// Every key of the rig config's field table reaches the RigConfig. The rig parser reads its top
// level key by key, and once accepted `store` (schema, known keys) without reading it: every
// station wrote to ./tumblerig.db whatever its config said. Here a document gives each scalar key
// of the top level and of its generic objects (store, sim) a value other than its default, and the
// parsed struct must read that value back through the field's own accessor. Keys that named
// parsers read (axes, arrays, maps) are listed by name and tested where those parsers are; a new
// key must be in one group or the other, so it cannot be accepted and silently dropped again.
#include <cmath>
#include <optional>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "config/fields.hpp"
#include "config/rig_config_parser.hpp"
#include "config/rig_fields.hpp"

using namespace tr::config;
using nlohmann::json;

namespace {

// Read by their own parsers, each with its own tests (test_rig_config_parser.cpp,
// test_dut_identity_config.cpp, test_invalid_examples.cpp); kind is the document's switch.
const std::set<std::string> kNamedParsers = {"$schema", "kind", "table", "flip", "devices", "buses", "sockets"};

double within(const Range& r, double preferred) {
  double v = preferred;
  if (r.min && v <= *r.min) v = *r.min + (r.max ? (*r.max - *r.min) / 3 : 1.0);
  if (r.max && v >= *r.max) v = r.min ? *r.min + (*r.max - *r.min) / 3 : *r.max - 1.0;
  return v;
}

// A valid value of `f` that differs from `def` (its default), or nullopt for a type not made here.
std::optional<json> other_value(const Field& f, const json& def) {
  switch (f.type) {
    case Type::number: {
      double v = within(f.range, def.is_number() ? def.get<double>() * 1.37 + 0.11 : 0.37);
      if (def.is_number() && v == def.get<double>()) v = within(f.range, v + 0.01);
      return v;
    }
    case Type::integer:
    case Type::unsigned_integer: {
      if (!f.values.empty()) {
        for (double v : f.values)
          if (!def.is_number() || v != def.get<double>()) return static_cast<long long>(v);
        return std::nullopt;
      }
      long long v = std::llround(within(f.range, def.is_number() ? def.get<double>() + 3 : 3));
      if (def.is_number() && v == def.get<long long>()) ++v;
      return v;
    }
    case Type::boolean:
      return !(def.is_boolean() && def.get<bool>());
    case Type::name:
      return "k-" + f.key.substr(0, 20);
    case Type::string:
      // Printable ASCII without spaces, 16+ characters: fits panel_token's pattern and store.db.
      return "s-" + f.key + "-0123456789abcdef";
    case Type::choice:
      for (const auto& c : f.choices)
        if (!def.is_string() || c != def.get<std::string>()) return c;
      return std::nullopt;
    default:
      return std::nullopt;
  }
}

struct Expectation {
  std::string pointer;
  const Field* field;
  const Field* outer;  // the object field holding it, or null at the top level
  json value;
};

}  // namespace

TEST(RigKeys, EveryKeyOfTheTableIsReadIntoTheConfig) {
  const Table& top = rig_table();
  json doc = {{"kind", "sim"}};
  std::vector<Expectation> expect;
  std::vector<std::string> unhandled;
  for (const Field& f : top.fields) {
    if (f.only_kind == "linux" || kNamedParsers.count(f.key)) continue;
    if (f.type == Type::object && f.member && f.table) {
      json nested = json::object();
      for (const Field& g : f.table->fields) {
        const json def = f.table->default_of ? f.table->default_of(g) : json();
        const auto v = g.get ? other_value(g, def) : std::nullopt;
        if (!v) {
          unhandled.push_back("/" + f.key + "/" + g.key);
          continue;
        }
        nested[g.key] = *v;
        expect.push_back({"/" + f.key + "/" + g.key, &g, &f, *v});
      }
      doc[f.key] = nested;
      continue;
    }
    const json def = top.default_of ? top.default_of(f) : json();
    const auto v = f.get ? other_value(f, def) : std::nullopt;
    if (!v) {
      unhandled.push_back("/" + f.key);
      continue;
    }
    doc[f.key] = *v;
    expect.push_back({"/" + f.key, &f, nullptr, *v});
  }
  EXPECT_TRUE(unhandled.empty()) << "keys neither made here nor read by a named parser: "
                                 << json(unhandled).dump();
  // A flip changeover needs its axis; the axis parser has its own tests.
  if (doc.value("changeover", "") == "flip_axis") doc["flip"] = json::object();
  RigConfig rig;
  try {
    rig = parse_rig_config(doc, "every-key.json");
  } catch (const std::exception& e) {
    FAIL() << e.what() << "\n" << doc.dump(2);
  }
  ASSERT_GE(expect.size(), 5u);  // station, panel_token, changeover, seed, gravity, sim's keys, store.db
  for (const auto& e : expect) {
    const void* obj = &rig;
    if (e.outer) obj = e.outer->member(&rig);
    const json got = e.field->get(obj);
    if (e.value.is_number() && got.is_number())
      EXPECT_DOUBLE_EQ(got.get<double>(), e.value.get<double>()) << e.pointer << " was not read";
    else
      EXPECT_EQ(got, e.value) << e.pointer << " was not read";
  }
}
