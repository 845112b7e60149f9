// Every file in tests/config/invalid/ is rejected by the parser with exactly the expected issues.
// check_schemas.py checks that the schema rejects them too (where a schema can express the rule).
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "config/json_reader.hpp"
#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
#include "test_helpers.hpp"

using namespace tr::config;
using namespace tr::config::testing;

namespace {

enum class Schema { rejects, cannot_express, not_json };

struct Example {
  std::string file;
  std::vector<PointerMessage> issues;
  Schema schema = Schema::rejects;
};

const std::vector<Example>& examples() {
  static const std::vector<Example> list{
      {"recipe_rate_type.json", {{"/capture/rate_hz", "expected a number ≥ 1 and ≤ 1000, found \"fast\""}}},
      {"recipe_unknown_key.json",
       {{"/capture/sampels", "unknown key; did you mean \"samples\"?"},
        {"/capture/samples", "required key missing; expected an integer ≥ 2 and ≤ 100000"}}},
      {"recipe_samples_range.json", {{"/capture/samples", "expected an integer ≥ 2 and ≤ 100000, found 1"}}},
      {"recipe_gravity_typo.json", {{"/gravity_mps2", "expected a number ≥ 9.7 and ≤ 9.9, found 98.123"}}},
      {"recipe_gravity_and_site.json",
       {{"/site", "expected either gravity_mps2 or site, found both (which g would eq. 2 use?)"}}},
      {"recipe_angle_range.json", {{"/segments/1/angles_deg/3", "expected a number ≥ -720 and ≤ 720, found 800"}}},
      {"recipe_no_segments.json", {{"/segments", "expected a non-empty array of segments, found an empty array"}}},
      {"recipe_one_stop.json",
       {{"/segments/0/angles_deg",
         "expected an array of at least 2 angles in degrees (a std needs 2 stops), found an array of 1"}}},
      {"recipe_duplicate_id.json", {{"/devices/1/id", "duplicate device id \"mpu\" (also at /devices/0)"}},
       Schema::cannot_express},
      {"recipe_duplicate_address.json",
       {{"/devices/1/address", "two devices at bus \"i2c-1\" address 0x68 (also /devices/0)"}},
       Schema::cannot_express},
      {"recipe_address_range.json",
       {{"/devices/0/address", "expected a 7-bit I2C address 0x03..0x77 written as \"0x68\" or 104, found \"0x80\""}}},
      {"recipe_limit_nonpositive.json",
       {{"/limits/g_norm_std_max_mps2", "expected a number > 0 and ≤ 100, found 0"}}},
      {"recipe_missing_limit.json",
       {{"/limits/g_norm_corrected_std_max_mps2", "required key missing; expected a number > 0 and ≤ 100"}}},
      {"recipe_offset_stop_not_in_schedule.json",
       {{"/offset_stops/x/angle_deg", "expected an angle of the Z segment's schedule, found 7 (not a stop of that segment)"}},
       Schema::cannot_express},
      {"recipe_range_g.json", {{"/capture/range_g", "expected a full scale of 2, 4, 8 or 16, found 3"}}},
      {"recipe_bad_model.json",
       {{"/devices/0/model", "expected \"mpu9250\" or \"lsm9ds1\", found \"mpu9520\"; did you mean \"mpu9250\"?"}}},
      {"recipe_duplicate_axis.json",
       {{"/segments/1/axis", "axis \"Z\" already swept by /segments/0; each axis may appear in one segment only"}},
       Schema::cannot_express},
      {"recipe_duplicate_stop.json",
       {{"/segments/0/angles_deg/2", "duplicate stop 90 (already at index 1); every stop is measured once"}},
       Schema::cannot_express},
      {"recipe_name_path.json",
       {{"/name",
         "expected a name of letters, digits, '.', '_' or '-' (used as a folder name), found \"x/../y\""}}},
      {"recipe_multiple_errors.json",
       {{"/limtis", "unknown key; did you mean \"limits\"?"},
        {"/devices/0/bus", "expected a name of 1 to 64 letters, digits, '_', '-' or '.', found \"i2c 1\""},
        {"/gravity_mps2", "expected a number ≥ 9.7 and ≤ 9.9, found \"9.81\""},
        {"/segments/0/angles_deg/2", "expected a number ≥ -720 and ≤ 720, found null"},
        {"/capture/rate_hz", "expected a number ≥ 1 and ≤ 1000, found 0"},
        {"/limits",
         "required key missing; expected an object with g_norm_std_max_mps2 and g_norm_corrected_std_max_mps2"}}},
      {"recipe_duplicate_key.json", {{"/capture/samples", "duplicate key (the JSON holds it twice)"}}, Schema::not_json},
      {"recipe_not_json.json",
       {{"", "not valid JSON at line 3, column 38: syntax error while parsing object key - unexpected '}'; "
             "expected string literal"}},
       Schema::not_json},

      {"rig_bias_not_vec3.json",
       {{"/devices/0/bias_mps2", "expected an array [x, y, z] of 3 numbers, found an array of 2"}}},
      {"rig_unknown_key.json", {{"/seeed", "unknown key; did you mean \"seed\"?"}}},
      {"rig_store_db.json",
       {{"/store/dbname", "unknown key; expected one of \"db\""},
        {"/store/db", "expected a SQLite file path or a postgresql:// URI, found \"\""}}},
      {"rig_bad_kind.json", {{"/kind", "expected \"sim\" or \"linux\", found \"simulated\""}}},
      {"rig_flip_missing.json",
       {{"/flip", "required key missing; expected a stepper axis object (changeover is \"flip_axis\")"}}},
      {"rig_duplicate_device.json",
       {{"/devices/1/address", "two simulated devices at bus \"i2c-1\" address 0x68 (also /devices/0)"}},
       Schema::cannot_express},
      {"rig_scale_range.json", {{"/devices/0/scale_factor/2", "expected a number ≥ 0.5 and ≤ 1.5, found 100"}}},
      {"rig_sim_tunable_range.json", {{"/sim/backlash_deg", "expected a number ≥ 0 and ≤ 10, found -1"}}},
      {"rig_linux_missing_step.json",
       {{"/table/step",
         "required key missing; expected a GPIO line {\"chip\": \"gpiochip0\", \"offset\": 17} or {\"chip\": ..., "
         "\"name\": ...}"}}},
      {"rig_linux_sim_key_and_line_neither.json",
       {{"/seed", "only allowed when kind is \"sim\""},
        {"/table/dir", "expected \"offset\" (line number) or \"name\" (line name) of the GPIO line, found neither"}}},
      {"rig_step_rate.json",
       {{"/table/max_speed_deg_s",
         "expected a speed whose step rate fits step_high_us 100 (≤ 5000 steps/s, i.e. ≤ 562.5 deg/s), found 900 "
         "(8000 steps/s)"}},
       Schema::cannot_express},
      {"rig_bus_path.json",
       {{"/buses/i2c-1", "expected an absolute device path such as \"/dev/i2c-1\", found \"dev/i2c-1\""}}},
      {"rig_axis_enums.json",
       {{"/table/microsteps", "expected a power of two 1, 2, 4, … 256, found 12"},
        {"/table/approach_direction", "expected +1 or -1, found 0"}}},
  };
  return list;
}

bool is_rig(const std::string& file) { return file.rfind("rig_", 0) == 0; }

}  // namespace

TEST(InvalidExamples, EveryFileHasAnExpectation) {
  std::set<std::string> listed;
  for (const auto& e : examples()) listed.insert(e.file);
  for (const auto& entry : std::filesystem::directory_iterator(source_path("tests/config/invalid")))
    EXPECT_TRUE(listed.count(entry.path().filename().string())) << entry.path() << " has no expectation";
  EXPECT_GE(listed.size(), 30u);
}

TEST(InvalidExamples, ParserGivesExactlyTheExpectedIssues) {
  for (const auto& e : examples()) {
    SCOPED_TRACE(e.file);
    const std::string path = invalid_path(e.file);
    auto issues = issues_of([&] {
      if (is_rig(e.file)) load_rig_config(path);
      else load_recipe(path);
    });
    EXPECT_EQ(issues, e.issues);
  }
}

TEST(InvalidExamples, WhatRendersFilePointerMessagePerLine) {
  const std::string path = invalid_path("recipe_rate_type.json");
  try {
    load_recipe(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": /capture/rate_hz: expected a number ≥ 1 and ≤ 1000, found \"fast\"");
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].file, path);
  }
}
