// The fixture's sockets (rig config) and the parts' identity (recipe dut): issue 11.
#include <gtest/gtest.h>

#include "config/json_reader.hpp"
#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
#include "test_helpers.hpp"

using namespace tr::config;
using namespace tr::config::testing;
using nlohmann::json;

namespace {

Recipe eol_recipe() { return load_recipe(source_path("fixtures/recipes/eol_8dut.json")); }

json recipe_json() { return load_json_file(source_path("fixtures/recipes/eol_8dut.json")); }

}  // namespace

TEST(Sockets, ParsedAndMappedByBusAndAddress) {
  const RigConfig rig = parse_rig_config(json::parse(R"({"kind": "sim", "sockets": [
      {"bus": "i2c-1", "address": "0x69", "label": "B1", "number": 2},
      {"bus": "i2c-1", "address": "0x68", "label": "A1", "number": 1}]})"), "s.json");
  ASSERT_EQ(rig.sockets.size(), 2u);
  EXPECT_EQ(rig.sockets[0].label, "B1");
  EXPECT_EQ(rig.sockets[0].address, 0x69);
  EXPECT_EQ(rig.sockets[1].number, 1);
  Recipe r = eol_recipe();
  r.devices.resize(2);  // dut1 at i2c-1 0x68, dut2 at i2c-1 0x69
  const auto s0 = dut_socket(rig, r, 0), s1 = dut_socket(rig, r, 1);
  EXPECT_EQ(s0.label, "A1");
  EXPECT_EQ(s0.number, 1);
  EXPECT_EQ(s1.label, "B1");
  EXPECT_EQ(s1.number, 2);
  EXPECT_NO_THROW(check_rig_against_recipe(rig, r));
}

// The rig config's store.db is the station's results store (run, db sync, yield, spc). It was once
// accepted by the schema and the parser's key list but never read, so every station wrote to
// ./tumblerig.db whatever its config said.
TEST(StoreConfig, TheRigConfigsDbIsRead) {
  EXPECT_EQ(default_sim_rig().store.db, "./tumblerig.db");
  EXPECT_EQ(parse_rig_config(json::parse(R"({"kind": "sim"})"), "s.json").store.db, "./tumblerig.db");
  EXPECT_EQ(parse_rig_config(json::parse(R"({"kind": "sim", "store": {"db": "/var/lib/tumblerig/st1.db"}})"), "s.json")
                .store.db,
            "/var/lib/tumblerig/st1.db");
  EXPECT_EQ(parse_rig_config(json::parse(R"({"kind": "sim", "store": {}})"), "s.json").store.db, "./tumblerig.db");
  EXPECT_EQ(issues_of([] { parse_rig_config(json::parse(R"({"kind": "sim", "store": "line.db"})"), "s.json"); }),
            (std::vector<PointerMessage>{{"/store", "expected an object, found \"line.db\""}}));
}

TEST(Sockets, WithoutThemEachDeviceIsItsOwnSocket) {
  const Recipe r = eol_recipe();
  const RigConfig rig = default_sim_rig();
  const auto s = dut_socket(rig, r, 4);
  EXPECT_EQ(s.label, "dut5");
  EXPECT_EQ(s.number, 5);
}

TEST(Sockets, DuplicatesRefused) {
  EXPECT_EQ(issues_of([] {
              parse_rig_config(json::parse(R"({"kind": "sim", "sockets": [
                  {"bus": "i2c-1", "address": "0x68", "label": "A1", "number": 1},
                  {"bus": "i2c-1", "address": "0x68", "label": "A1", "number": 1}]})"), "s.json");
            }),
            (std::vector<PointerMessage>{
                {"/sockets/1/address", "two sockets at bus \"i2c-1\" address 0x68 (also /sockets/0)"},
                {"/sockets/1/label", "two sockets labelled \"A1\" (also /sockets/0)"},
                {"/sockets/1/number", "two sockets numbered 1 (also /sockets/0)"}}));
}

TEST(Sockets, EveryRecipeDeviceNeedsOne) {
  const RigConfig rig = parse_rig_config(
      json::parse(R"({"kind": "sim", "sockets": [{"bus": "i2c-1", "address": "0x68", "label": "A1", "number": 1}]})"),
      "s.json");
  Recipe r = eol_recipe();
  r.devices.resize(2);
  const auto issues = issues_of([&] { check_rig_against_recipe(rig, r); });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].first, "/devices/1");
  EXPECT_NE(issues[0].second.find("no socket at bus \"i2c-1\" address 0x69"), std::string::npos) << issues[0].second;
}

TEST(RecipeDut, PatternAndPartNumber) {
  json j = recipe_json();
  j["dut"] = {{"serial_pattern", "SN[0-9]{4}"}, {"part_number", "ACC-9250-A"}};
  const Recipe r = parse_recipe(j, "r.json");
  EXPECT_EQ(r.dut.serial_pattern.value_or(""), "SN[0-9]{4}");
  EXPECT_EQ(r.dut.part_number.value_or(""), "ACC-9250-A");
  EXPECT_FALSE(eol_recipe().dut.serial_pattern.has_value());
}

TEST(RecipeDut, BadRegexAndUnknownKeyRefused) {
  json j = recipe_json();
  j["dut"] = {{"serial_pattern", "SN[0-9"}};
  const auto issues = issues_of([&] { parse_recipe(j, "r.json"); });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].first, "/dut/serial_pattern");
  EXPECT_NE(issues[0].second.find("expected an ECMAScript regular expression, found \"SN[0-9\""), std::string::npos);
  j["dut"] = {{"serial", "x"}};
  const auto unknown = issues_of([&] { parse_recipe(j, "r.json"); });
  ASSERT_EQ(unknown.size(), 1u);
  EXPECT_EQ(unknown[0].first, "/dut/serial");
}
