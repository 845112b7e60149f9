#include <gtest/gtest.h>

#include "config/json_reader.hpp"
#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
#include "test_helpers.hpp"

using namespace tr::config;
using namespace tr::config::testing;
using nlohmann::json;

namespace {

Recipe paper_recipe() { return load_recipe(source_path("fixtures/recipes/paper_procedure.json")); }

void expect_default_axis(const StepperAxisConfig& a, const std::string& name) {
  const StepperAxisConfig d;
  EXPECT_EQ(a.name, name);
  EXPECT_TRUE(a.enable.active_low);
  EXPECT_FALSE(a.step.active_low);
  EXPECT_DOUBLE_EQ(a.full_steps_per_rev, d.full_steps_per_rev);
  EXPECT_EQ(a.microsteps, d.microsteps);
  EXPECT_DOUBLE_EQ(a.max_speed_deg_s, d.max_speed_deg_s);
  EXPECT_DOUBLE_EQ(a.max_travel_deg, d.max_travel_deg);
  EXPECT_EQ(a.approach_direction, +1);
  EXPECT_FALSE(a.home.has_value());
}

}  // namespace

TEST(RigConfig, PaperSimFixture) {
  const std::string path = source_path("fixtures/rigs/paper_sim.json");
  RigConfig rig = load_rig_config(path);
  EXPECT_EQ(rig.source, path);
  EXPECT_EQ(rig.kind, "sim");
  EXPECT_EQ(rig.sim.seed, 2019u);
  ASSERT_TRUE(rig.sim.gravity_mps2);
  EXPECT_DOUBLE_EQ(*rig.sim.gravity_mps2, 9.8123);
  EXPECT_FALSE(rig.sim.devices_from_recipe);
  ASSERT_EQ(rig.sim.devices.size(), 2u);
  const auto& mpu = rig.sim.devices[0];
  EXPECT_EQ(mpu.bus, "i2c-1");
  EXPECT_EQ(mpu.address, 0x68);
  EXPECT_EQ(mpu.model, ChipModel::mpu9250);
  EXPECT_EQ(mpu.bias_mps2, (std::array<double, 3>{0.340, 0.288, 0.275}));
  EXPECT_EQ(mpu.scale_factor, (std::array<double, 3>{1, 1, 1}));
  const auto& lsm = rig.sim.devices[1];
  EXPECT_EQ(lsm.address, 0x6a);
  EXPECT_EQ(lsm.model, ChipModel::lsm9ds1);
  EXPECT_EQ(lsm.bias_mps2, (std::array<double, 3>{0.150, -0.160, 0.070}));
  EXPECT_NO_THROW(check_rig_against_recipe(rig, paper_recipe()));
}

TEST(RigConfig, ContractKeysOnlySimRigIsComplete) {
  RigConfig rig = parse_rig_config(json::parse(R"({
    "kind": "sim", "seed": 5, "gravity_mps2": 9.81,
    "devices": [{"bus": "i2c-1", "address": 104, "model": "mpu9250", "bias_mps2": [0.1, 0.2, 0.3]}]
  })"), "min.json");
  const SimWorldConfig dw;
  EXPECT_EQ(rig.station, "sim-station");
  EXPECT_EQ(rig.changeover, Changeover::remount);
  EXPECT_FALSE(rig.flip.has_value());
  EXPECT_TRUE(rig.buses.empty());
  expect_default_axis(rig.table, "table");
  ASSERT_EQ(rig.sim.devices.size(), 1u);
  const auto& d = rig.sim.devices[0];
  EXPECT_EQ(d.scale_factor, (std::array<double, 3>{1, 1, 1}));
  EXPECT_EQ(d.misalignment_deg, (std::array<double, 3>{0, 0, 0}));
  EXPECT_FALSE(d.noise_ug_per_rthz.has_value());
  EXPECT_FALSE(d.absent);
  EXPECT_FALSE(d.who_am_i.has_value());
  EXPECT_DOUBLE_EQ(rig.sim.initial_angle_deg, dw.initial_angle_deg);
  EXPECT_DOUBLE_EQ(rig.sim.backlash_deg, dw.backlash_deg);
  EXPECT_DOUBLE_EQ(rig.sim.home_switch_width_deg, dw.home_switch_width_deg);
  EXPECT_DOUBLE_EQ(rig.sim.ringing_deg, dw.ringing_deg);
  EXPECT_DOUBLE_EQ(rig.sim.ringing_tau_s, dw.ringing_tau_s);
}

TEST(RigConfig, KindAloneIsASimOfTheRecipesDevices) {
  RigConfig rig = parse_rig_config(json{{"kind", "sim"}}, "k.json");
  EXPECT_TRUE(rig.sim.devices_from_recipe);
  EXPECT_EQ(rig.sim.seed, 1u);
  EXPECT_FALSE(rig.sim.gravity_mps2.has_value());
  EXPECT_NO_THROW(check_rig_against_recipe(rig, paper_recipe()));
}

TEST(RigConfig, SimOptionalDeviceKeysAndTunables) {
  RigConfig rig = parse_rig_config(json::parse(R"({
    "kind": "sim", "seed": 18446744073709551615,
    "devices": [{"bus": "i2c-1", "address": "0x68", "model": "mpu9250", "bias_mps2": [0, 0, 0],
                 "scale_factor": [1.01, 0.99, 1], "noise_ug_per_rthz": 300, "misalignment_deg": [0.5, -0.2, 0],
                 "cross_axis": [[0, 0.015, 0], [0, 0, 0], [-0.02, 0, 0]],
                 "absent": true, "who_am_i": "0x73"},
                {"bus": "i2c-1", "address": "0x69", "model": "mpu9250", "who_am_i": 113}],
    "sim": {"initial_angle_deg": -10, "backlash_deg": 0, "home_switch_width_deg": 2, "ringing_deg": 0, "ringing_tau_s": 0.2}
  })"), "s.json");
  EXPECT_EQ(rig.sim.seed, 18446744073709551615ull);
  const auto& d = rig.sim.devices[0];
  EXPECT_EQ(d.scale_factor, (std::array<double, 3>{1.01, 0.99, 1}));
  EXPECT_DOUBLE_EQ(*d.noise_ug_per_rthz, 300);
  EXPECT_EQ(d.misalignment_deg, (std::array<double, 3>{0.5, -0.2, 0}));
  // fractions in the file, % inside: xy, xz, yx, yz, zx, zy
  EXPECT_NEAR(d.cross_axis_pct[0], 1.5, 1e-12);
  EXPECT_NEAR(d.cross_axis_pct[4], -2, 1e-12);
  EXPECT_EQ(d.cross_axis_pct[1], 0);
  EXPECT_EQ(rig.sim.devices[1].cross_axis_pct, (std::array<double, 6>{0, 0, 0, 0, 0, 0}));
  EXPECT_TRUE(d.absent);
  EXPECT_EQ(*d.who_am_i, 0x73);
  EXPECT_EQ(*rig.sim.devices[1].who_am_i, 113);
  EXPECT_EQ(rig.sim.devices[1].bias_mps2, (std::array<double, 3>{0, 0, 0}));
  EXPECT_DOUBLE_EQ(rig.sim.initial_angle_deg, -10);
  EXPECT_DOUBLE_EQ(rig.sim.backlash_deg, 0);
  EXPECT_DOUBLE_EQ(rig.sim.home_switch_width_deg, 2);
  EXPECT_DOUBLE_EQ(rig.sim.ringing_deg, 0);
  EXPECT_DOUBLE_EQ(rig.sim.ringing_tau_s, 0.2);
}

TEST(RigConfig, SimFlipFixture) {
  RigConfig rig = load_rig_config(source_path("fixtures/rigs/sim_flip.json"));
  EXPECT_EQ(rig.changeover, Changeover::flip_axis);
  ASSERT_TRUE(rig.flip.has_value());
  EXPECT_EQ(rig.flip->name, "flip");
  EXPECT_EQ(*rig.flip->step.offset, 5u);
  EXPECT_DOUBLE_EQ(rig.flip->max_travel_deg, 180);
  EXPECT_EQ(*rig.table.step.offset, 17u);
  EXPECT_NO_THROW(check_rig_against_recipe(rig, paper_recipe()));
}

TEST(RigConfig, StationRpiFixture) {
  RigConfig rig = load_rig_config(source_path("fixtures/rigs/station_rpi.json"));
  EXPECT_EQ(rig.kind, "linux");
  EXPECT_EQ(rig.station, "rpi-line1");
  EXPECT_EQ(rig.table.step.chip, "gpiochip0");
  EXPECT_EQ(*rig.table.step.offset, 17u);
  EXPECT_EQ(*rig.table.dir.offset, 27u);
  EXPECT_EQ(*rig.table.enable.offset, 22u);
  EXPECT_TRUE(rig.table.enable.active_low);
  ASSERT_TRUE(rig.table.home);
  EXPECT_EQ(*rig.table.home->offset, 23u);
  EXPECT_TRUE(rig.table.home->active_low);
  ASSERT_TRUE(rig.flip);
  EXPECT_EQ(*rig.flip->step.offset, 5u);
  EXPECT_EQ(*rig.flip->dir.offset, 6u);
  EXPECT_EQ(*rig.flip->enable.offset, 13u);
  EXPECT_TRUE(rig.flip->enable.active_low);  // default for ENABLE
  EXPECT_EQ(*rig.flip->home->offset, 19u);
  EXPECT_EQ(bus_device_path(rig, "i2c-1"), "/dev/i2c-1");
  EXPECT_EQ(bus_device_path(rig, "i2c-7"), "/dev/i2c-7");
  EXPECT_NEAR(steps_per_deg(rig.table), 3200.0 / 360.0, 1e-12);
  EXPECT_NO_THROW(check_rig_against_recipe(rig, paper_recipe()));
}

TEST(RigConfig, LineByNameAndAllAxisKeys) {
  RigConfig rig = parse_rig_config(json::parse(R"({
    "kind": "linux", "station": "bench",
    "buses": {"i2c-1": "/dev/i2c-11"},
    "table": {"step": {"chip": "gpiochip1", "name": "STEP"}, "dir": {"name": "DIR", "offset": 3},
              "enable": {"offset": 4, "active_low": false}, "home": {"name": "HOME"},
              "dir_positive_high": false, "full_steps_per_rev": 400, "microsteps": 8, "gear_ratio": 3,
              "max_speed_deg_s": 60, "accel_deg_s2": 90, "step_high_us": 5, "dir_setup_us": 2,
              "enable_settle_ms": 10, "approach_direction": -1, "approach_deg": 3, "home_offset_deg": -5,
              "home_fast_deg_s": 20, "home_slow_deg_s": 2, "home_backoff_deg": 4, "home_timeout_s": 60,
              "max_travel_deg": 400, "hold_current_between_stops": false}
  })"), "l.json");
  const auto& t = rig.table;
  EXPECT_EQ(t.step.chip, "gpiochip1");
  EXPECT_EQ(*t.step.name, "STEP");
  EXPECT_FALSE(t.step.offset);
  EXPECT_EQ(*t.dir.name, "DIR");
  EXPECT_EQ(*t.dir.offset, 3u);
  EXPECT_FALSE(t.enable.active_low);
  EXPECT_EQ(*t.home->name, "HOME");
  EXPECT_FALSE(t.dir_positive_high);
  EXPECT_DOUBLE_EQ(t.full_steps_per_rev, 400);
  EXPECT_EQ(t.microsteps, 8);
  EXPECT_DOUBLE_EQ(t.gear_ratio, 3);
  EXPECT_DOUBLE_EQ(t.max_speed_deg_s, 60);
  EXPECT_DOUBLE_EQ(t.accel_deg_s2, 90);
  EXPECT_DOUBLE_EQ(t.step_high_us, 5);
  EXPECT_DOUBLE_EQ(t.dir_setup_us, 2);
  EXPECT_DOUBLE_EQ(t.enable_settle_ms, 10);
  EXPECT_EQ(t.approach_direction, -1);
  EXPECT_DOUBLE_EQ(t.approach_deg, 3);
  EXPECT_DOUBLE_EQ(t.home_offset_deg, -5);
  EXPECT_DOUBLE_EQ(t.home_fast_deg_s, 20);
  EXPECT_DOUBLE_EQ(t.home_slow_deg_s, 2);
  EXPECT_DOUBLE_EQ(t.home_backoff_deg, 4);
  EXPECT_DOUBLE_EQ(t.home_timeout_s, 60);
  EXPECT_DOUBLE_EQ(t.max_travel_deg, 400);
  EXPECT_FALSE(t.hold_current_between_stops);
  EXPECT_EQ(bus_device_path(rig, "i2c-1"), "/dev/i2c-11");
}

TEST(RigConfig, LinuxNeedsStationTableAndLines) {
  EXPECT_EQ(issues_of([] { parse_rig_config(json{{"kind", "linux"}}, "l.json"); }),
            (std::vector<PointerMessage>{{"/station", "required key missing; expected a name"},
                                         {"/table", "required key missing; expected a stepper axis object"}}));
  auto issues = issues_of([] {
    parse_rig_config(json::parse(R"({"kind": "linux", "station": "s", "table": {}, "devices": [],
                                     "changeover": "flip_axis", "flip": {"step": {"offset": 1}}})"), "l.json");
  });
  std::vector<std::string> pointers;
  for (const auto& [p, m] : issues) pointers.push_back(p);
  EXPECT_EQ(pointers, (std::vector<std::string>{"/devices", "/table/step", "/table/dir", "/table/enable", "/flip/dir",
                                                "/flip/enable"}));
}

TEST(RigConfig, AxisRelationsAreChecked) {
  EXPECT_EQ(issues_of([] {
              parse_rig_config(json::parse(R"({"kind": "sim", "table": {"max_speed_deg_s": 20,
                                              "home_fast_deg_s": 25, "home_slow_deg_s": 30}})"), "r.json");
            }),
            (std::vector<PointerMessage>{{"/table/home_slow_deg_s", "expected a number ≤ home_fast_deg_s (25), found 30"},
                                         {"/table/home_fast_deg_s", "expected a number ≤ max_speed_deg_s (20), found 25"}}));
}

TEST(RigConfig, NotAnObject) {
  EXPECT_EQ(issues_of([] { parse_rig_config(json("sim"), "r.json"); }),
            (std::vector<PointerMessage>{{"", "expected an object, found \"sim\""}}));
  EXPECT_EQ(issues_of([] { parse_rig_config(json::object(), "r.json"); }),
            (std::vector<PointerMessage>{{"/kind", "required key missing; expected \"sim\" or \"linux\""}}));
}

TEST(RigConfig, DefaultSimRig) {
  RigConfig rig = default_sim_rig();
  EXPECT_EQ(rig.kind, "sim");
  EXPECT_EQ(rig.source, "<built-in>");
  EXPECT_TRUE(rig.sim.devices_from_recipe);
  EXPECT_TRUE(rig.sim.devices.empty());
  EXPECT_TRUE(rig.table.enable.active_low);
  EXPECT_NO_THROW(check_rig_against_recipe(rig, paper_recipe()));
  EXPECT_NO_THROW(check_rig_against_recipe(rig, load_recipe(source_path("fixtures/recipes/eol_8dut.json"))));
}

TEST(CheckRigAgainstRecipe, MissingDeviceAndModelMismatch) {
  Recipe recipe = paper_recipe();
  recipe.source = "recipe.json";
  RigConfig rig = parse_rig_config(json::parse(R"({"kind": "sim", "devices": [
      {"bus": "i2c-1", "address": "0x68", "model": "lsm9ds1", "who_am_i": "0x71"},
      {"bus": "i2c-2", "address": "0x6a", "model": "lsm9ds1"}]})"), "rig.json");
  try {
    check_rig_against_recipe(rig, recipe);
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 2u);
    EXPECT_EQ(e.issues()[0].file, "rig.json");
    EXPECT_EQ(e.issues()[1].file, "recipe.json");
    EXPECT_EQ(std::string(e.what()),
              "rig.json: /devices/0/model: expected \"mpu9250\" (recipe device \"mpu\" at bus \"i2c-1\" address 0x68 in "
              "recipe.json), found \"lsm9ds1\"; simulate a wrong chip with who_am_i instead\n"
              "recipe.json: /devices/1: no simulated device at bus \"i2c-1\" address 0x6a in rig.json (add it to the "
              "rig's devices, or drop the rig's devices list to simulate the recipe's)");
  }
}

TEST(CheckRigAgainstRecipe, ExtraSimDevicesAreFine) {
  RigConfig rig = load_rig_config(source_path("fixtures/rigs/paper_sim.json"));
  Recipe recipe = paper_recipe();
  recipe.devices.pop_back();
  EXPECT_NO_THROW(check_rig_against_recipe(rig, recipe));
}

TEST(CheckRigAgainstRecipe, FlipAxisWithoutFlipConfig) {
  RigConfig rig = default_sim_rig();
  rig.changeover = Changeover::flip_axis;  // built in code, bypassing the parser
  EXPECT_EQ(issues_of([&] { check_rig_against_recipe(rig, paper_recipe()); }),
            (std::vector<PointerMessage>{
                {"/flip", "required key missing; changeover \"flip_axis\" needs a flip axis"}}));
}

TEST(CheckRigAgainstRecipe, StopsBeyondTravel) {
  RigConfig rig = default_sim_rig();
  rig.table.max_travel_deg = 300;
  Recipe recipe = paper_recipe();
  recipe.segments.pop_back();
  auto issues = issues_of([&] { check_rig_against_recipe(rig, recipe); });
  // Approach +1 reaches a stop from below (overshoot leg at angle − 2): 300 itself fits exactly,
  // 315, 330 and 345 do not.
  ASSERT_EQ(issues.size(), 3u);
  EXPECT_EQ(issues[0].first, "/segments/0/angles_deg/21");
  EXPECT_EQ(issues[0].second,
            "expected an angle within the table's travel (max_travel_deg 300 from home at 0°, including approach_deg 2 "
            "in <built-in>), found 315");
  EXPECT_EQ(issues[2].first, "/segments/0/angles_deg/23");
  // Approach −1 overshoots above the stop: now 300 (via 302) is out too.
  rig.table.approach_direction = -1;
  auto issues_down = issues_of([&] { check_rig_against_recipe(rig, recipe); });
  ASSERT_EQ(issues_down.size(), 4u);
  EXPECT_EQ(issues_down[0].first, "/segments/0/angles_deg/20");
}

namespace {
// fixtures/rigs/sim_flip.json with some flip-axis keys changed.
RigConfig sim_flip_with(const json& flip_changes) {
  json j = load_json_file(source_path("fixtures/rigs/sim_flip.json"));
  j["flip"].update(flip_changes);
  return parse_rig_config(j, "sim_flip.json");
}
}  // namespace

TEST(CheckRigAgainstRecipe, FlipOvershootBeyondTravel) {
  Recipe recipe = paper_recipe();
  recipe.source = "recipe.json";
  // Approached from above (-1), the move to 90° goes to 92° first (rig/turntable.cpp waypoints).
  EXPECT_EQ(issues_of([&] {
              check_rig_against_recipe(sim_flip_with({{"approach_direction", -1}, {"max_travel_deg", 91}}), recipe);
            }),
            (std::vector<PointerMessage>{
                {"/flip/max_travel_deg",
                 "expected a travel of at least 92 from home at 0° so the flip axis reaches 90° for the Y segment "
                 "/segments/1 in recipe.json (approach_deg 2 against approach_direction -1 overshoots to 92°), "
                 "found 91"}}));
  try {
    check_rig_against_recipe(sim_flip_with({{"approach_direction", -1}, {"max_travel_deg", 91}}), recipe);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.issues().at(0).file, "sim_flip.json");
  }
  // Exactly enough travel passes; so does the fixture itself and the + approach (overshoot to 88°).
  EXPECT_NO_THROW(check_rig_against_recipe(sim_flip_with({{"approach_direction", -1}, {"max_travel_deg", 92}}), recipe));
  EXPECT_NO_THROW(check_rig_against_recipe(sim_flip_with({{"max_travel_deg", 90}}), recipe));
  // A Z-only recipe never flips to 90°.
  Recipe z_only = recipe;
  z_only.segments.pop_back();
  EXPECT_NO_THROW(
      check_rig_against_recipe(sim_flip_with({{"approach_direction", -1}, {"max_travel_deg", 3}}), z_only));
}

TEST(CheckRigAgainstRecipe, FlipTravelIsMeasuredFromHome) {
  Recipe recipe = paper_recipe();
  recipe.source = "recipe.json";
  // Home at 30°: 0° lies 30 away and its + approach overshoot at -5° lies 35 away; 90° is 60 away.
  auto issues = issues_of([&] {
    check_rig_against_recipe(
        sim_flip_with({{"home_offset_deg", 30}, {"approach_deg", 5}, {"max_travel_deg", 34}}), recipe);
  });
  EXPECT_EQ(issues, (std::vector<PointerMessage>{
                        {"/flip/max_travel_deg",
                         "expected a travel of at least 35 from home at 30° so the flip axis reaches 0° for the Z "
                         "segment /segments/0 in recipe.json (approach_deg 5 against approach_direction +1 overshoots "
                         "to -5°), found 34"},
                        {"/flip/max_travel_deg",
                         "expected a travel of at least 60 from home at 30° so the flip axis reaches 90° for the Y "
                         "segment /segments/1 in recipe.json (approach_deg 5 against approach_direction +1 overshoots "
                         "to 85°), found 34"}}));
  // Flip issues are collected with the table's.
  RigConfig rig = sim_flip_with({{"approach_direction", -1}, {"max_travel_deg", 91}});
  rig.table.max_travel_deg = 344;
  auto both = issues_of([&] { check_rig_against_recipe(rig, recipe); });
  ASSERT_EQ(both.size(), 3u);
  EXPECT_EQ(both[0].first, "/segments/0/angles_deg/23");
  EXPECT_EQ(both[1].first, "/segments/1/angles_deg/23");
  EXPECT_EQ(both[2].first, "/flip/max_travel_deg");
}

TEST(RigConfigParser, AGpioLineCanDoOneJobOnly) {
  auto j = nlohmann::json::parse(R"({"kind": "sim", "changeover": "flip_axis",
    "table": {"step": {"offset": 17}, "dir": {"offset": 27}, "enable": {"offset": 22}, "home": {"offset": 23}},
    "flip": {"step": {"offset": 5}, "dir": {"offset": 6}, "enable": {"offset": 13}, "home": {"offset": 23}}})");
  try {
    tr::config::parse_rig_config(j, "rig.json");
    FAIL() << "expected a ConfigError";
  } catch (const tr::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rig.json: /flip/home: this GPIO line (gpiochip0 23) is already used at /table/home"),
              std::string::npos)
        << e.what();
  }
  j["flip"]["home"]["offset"] = 19;
  EXPECT_NO_THROW(tr::config::parse_rig_config(j, "rig.json"));
}

TEST(RigConfig, SimCrossAxisTermsAreCheckedPerElement) {
  const auto issues = issues_of([] {
    parse_rig_config(json::parse(R"({"kind": "sim", "devices": [{"bus": "i2c-1", "address": "0x68", "model": "mpu9250",
                                     "cross_axis": [[0, 0.25, 0], [0, 1, "1"], [0, 0, 0]]}]})"),
                     "s.json");
  });
  EXPECT_EQ(issues, (std::vector<PointerMessage>{
                        {"/devices/0/cross_axis/0/1", "expected a number ≥ -0.2 and ≤ 0.2, found 0.25"},
                        {"/devices/0/cross_axis/1/1",
                         "expected 0 (the diagonal: an axis's own sensitivity is scale_factor), found 1"},
                        {"/devices/0/cross_axis/1/2", "expected a number ≥ -0.2 and ≤ 0.2, found \"1\""},
                    }));
  const auto shape = issues_of([] {
    parse_rig_config(json::parse(R"({"kind": "sim", "devices": [{"bus": "i2c-1", "address": "0x68",
                                     "model": "mpu9250", "cross_axis": [1, 2]}]})"),
                     "s.json");
  });
  ASSERT_EQ(shape.size(), 1u);
  EXPECT_EQ(shape[0].first, "/devices/0/cross_axis");
  EXPECT_NE(shape[0].second.find("a 3×3 array [[0, xy, xz], [yx, 0, yz], [zx, zy, 0]]"), std::string::npos)
      << shape[0].second;
}
