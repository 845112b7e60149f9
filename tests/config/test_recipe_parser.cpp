#include <fstream>

#include <gtest/gtest.h>

#include <set>

#include "config/gravity.hpp"
#include "config/recipe_parser.hpp"
#include "test_helpers.hpp"

using namespace tr::config;
using namespace tr::config::testing;
using nlohmann::json;

namespace {

json small_recipe() {
  return json::parse(R"({
    "devices": [{"id": "mpu", "model": "mpu9250", "bus": "i2c-1", "address": "0x68"}],
    "gravity_mps2": 9.8123,
    "segments": [{"axis": "Z", "angles_deg": [0, 90, 180, 270]}, {"axis": "Y", "angles_deg": [0, 90]}],
    "capture": {"samples": 50, "rate_hz": 100},
    "limits": {"g_norm_std_max_mps2": 0.5, "g_norm_corrected_std_max_mps2": 0.06}
  })");
}

std::vector<double> fifteen_degree_stops() {
  std::vector<double> a;
  for (int k = 0; k < 24; ++k) a.push_back(15.0 * k);
  return a;
}

}  // namespace

TEST(RecipeParser, PaperProcedureFixture) {
  const std::string path = source_path("fixtures/recipes/paper_procedure.json");
  Recipe r = load_recipe(path);
  EXPECT_EQ(r.source, path);
  EXPECT_EQ(r.name, "paper_procedure");
  ASSERT_EQ(r.devices.size(), 2u);
  EXPECT_EQ(r.devices[0].id, "mpu");
  EXPECT_EQ(r.devices[0].model, ChipModel::mpu9250);
  EXPECT_EQ(r.devices[0].bus, "i2c-1");
  EXPECT_EQ(r.devices[0].address, 0x68);
  EXPECT_EQ(r.devices[1].id, "lsm");
  EXPECT_EQ(r.devices[1].model, ChipModel::lsm9ds1);
  EXPECT_EQ(r.devices[1].address, 0x6a);
  EXPECT_DOUBLE_EQ(r.gravity_mps2, 9.8123);
  ASSERT_EQ(r.segments.size(), 2u);
  EXPECT_EQ(r.segments[0].axis, SweepAxis::Z);
  EXPECT_EQ(r.segments[1].axis, SweepAxis::Y);
  EXPECT_EQ(r.segments[0].angles_deg, fifteen_degree_stops());
  EXPECT_EQ(r.segments[1].angles_deg, fifteen_degree_stops());
  EXPECT_EQ(r.capture.samples, 500);
  EXPECT_DOUBLE_EQ(r.capture.rate_hz, 100);
  EXPECT_DOUBLE_EQ(r.limits.g_norm_std_max_mps2, 0.92);  // from `tumblerig limits` (README)
  EXPECT_DOUBLE_EQ(r.limits.g_norm_corrected_std_max_mps2, 0.37);
}

TEST(RecipeParser, Eol8DutFixture) {
  Recipe r = load_recipe(source_path("fixtures/recipes/eol_8dut.json"));
  ASSERT_EQ(r.devices.size(), 8u);
  const struct { const char* id; ChipModel m; const char* bus; uint8_t a; } want[] = {
      {"dut1", ChipModel::mpu9250, "i2c-1", 0x68}, {"dut2", ChipModel::mpu9250, "i2c-1", 0x69},
      {"dut3", ChipModel::mpu9250, "i2c-2", 0x68}, {"dut4", ChipModel::mpu9250, "i2c-2", 0x69},
      {"dut5", ChipModel::lsm9ds1, "i2c-1", 0x6a}, {"dut6", ChipModel::lsm9ds1, "i2c-1", 0x6b},
      {"dut7", ChipModel::lsm9ds1, "i2c-2", 0x6a}, {"dut8", ChipModel::lsm9ds1, "i2c-2", 0x6b}};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(r.devices[i].id, want[i].id);
    EXPECT_EQ(r.devices[i].model, want[i].m);
    EXPECT_EQ(r.devices[i].bus, want[i].bus);
    EXPECT_EQ(r.devices[i].address, want[i].a);
  }
  EXPECT_EQ(r.segments[0].angles_deg, fifteen_degree_stops());
  EXPECT_EQ(r.capture.samples, 500);
  EXPECT_DOUBLE_EQ(r.limits.g_norm_std_max_mps2, 0.92);
  EXPECT_DOUBLE_EQ(r.limits.g_norm_corrected_std_max_mps2, 0.37);
}

TEST(RecipeParser, DefaultsAreFilled) {
  Recipe r = parse_recipe(small_recipe(), "dir/small.json");
  EXPECT_EQ(r.name, "small");  // file stem when no name is given
  EXPECT_EQ(r.source, "dir/small.json");
  EXPECT_DOUBLE_EQ(r.capture.range_g, 2);
  EXPECT_FALSE(r.capture.bandwidth_hz.has_value());
  EXPECT_DOUBLE_EQ(r.capture.settle_s, 0.0);  // the stillness gate decides
  EXPECT_DOUBLE_EQ(r.capture.still_window_s, 0.1);
  EXPECT_DOUBLE_EQ(r.capture.still_timeout_s, 10.0);
  EXPECT_FALSE(r.limits.g_norm_corrected_mean_tol_mps2.has_value());
  EXPECT_FALSE(r.limits.offset_abs_max_mps2.has_value());
  for (const auto& s : r.offset_stops) EXPECT_FALSE(s.has_value());
}

TEST(RecipeParser, OptionalKeysAreRead) {
  json j = small_recipe();
  j["$schema"] = "../schemas/recipe.schema.json";
  j["name"] = "custom";
  j["capture"]["range_g"] = 8;
  j["capture"]["bandwidth_hz"] = 44;
  j["capture"]["settle_s"] = 1.5;
  j["limits"]["g_norm_corrected_mean_tol_mps2"] = 0.02;
  j["limits"]["offset_abs_max_mps2"] = 0.8;
  j["offset_stops"] = {{"x", {{"segment", "Z"}, {"angle_deg", 90}}}, {"z", {{"segment", "Y"}, {"angle_deg", 0}}}};
  Recipe r = parse_recipe(j, "x.json");
  EXPECT_EQ(r.name, "custom");
  EXPECT_DOUBLE_EQ(r.capture.range_g, 8);
  EXPECT_DOUBLE_EQ(*r.capture.bandwidth_hz, 44);
  EXPECT_DOUBLE_EQ(r.capture.settle_s, 1.5);
  EXPECT_DOUBLE_EQ(*r.limits.g_norm_corrected_mean_tol_mps2, 0.02);
  EXPECT_DOUBLE_EQ(*r.limits.offset_abs_max_mps2, 0.8);
  ASSERT_TRUE(r.offset_stops[0]);
  EXPECT_EQ(r.offset_stops[0]->segment, SweepAxis::Z);
  EXPECT_DOUBLE_EQ(r.offset_stops[0]->angle_deg, 90);
  EXPECT_FALSE(r.offset_stops[1]);
  ASSERT_TRUE(r.offset_stops[2]);
  EXPECT_EQ(r.offset_stops[2]->segment, SweepAxis::Y);
}

TEST(RecipeParser, AddressFormsHexStringAndInteger) {
  for (const json& form : {json("0x68"), json("0X68"), json(104), json(104.0)}) {
    json j = small_recipe();
    j["devices"][0]["address"] = form;
    EXPECT_EQ(parse_recipe(j, "r.json").devices[0].address, 0x68) << form.dump();
  }
  json j = small_recipe();
  j["devices"][0]["address"] = "0x3";
  EXPECT_EQ(parse_recipe(j, "r.json").devices[0].address, 0x03);
  j["devices"][0]["address"] = 0x77;
  EXPECT_EQ(parse_recipe(j, "r.json").devices[0].address, 0x77);
  const std::string want = "expected a 7-bit I2C address 0x03..0x77 written as \"0x68\" or 104, found ";
  for (const auto& [bad, shown] : std::vector<std::pair<json, std::string>>{
           {json("68"), "\"68\""}, {json("0x"), "\"0x\""}, {json("0xzz"), "\"0xzz\""}, {json(2), "2"},
           {json(120), "120"}, {json(104.5), "104.5"}, {json(-1), "-1"}, {json(true), "true"}, {json("0x068"), "\"0x068\""}}) {
    json k = small_recipe();
    k["devices"][0]["address"] = bad;
    auto issues = issues_of([&] { parse_recipe(k, "r.json"); });
    EXPECT_EQ(issues, (std::vector<PointerMessage>{{"/devices/0/address", want + shown}})) << bad.dump();
  }
}

TEST(RecipeParser, IntegerAcceptsIntegralFloatOnly) {
  json j = small_recipe();
  j["capture"]["samples"] = 50.0;
  EXPECT_EQ(parse_recipe(j, "r.json").capture.samples, 50);
  j["capture"]["samples"] = 50.5;
  EXPECT_EQ(issues_of([&] { parse_recipe(j, "r.json"); }),
            (std::vector<PointerMessage>{{"/capture/samples", "expected an integer ≥ 2 and ≤ 100000, found 50.5"}}));
}

TEST(RecipeParser, RangeEdgesAreInclusiveWhereDocumented) {
  json j = small_recipe();
  j["capture"]["samples"] = 2;
  j["capture"]["rate_hz"] = 1000;
  j["gravity_mps2"] = 9.7;
  j["segments"][0]["angles_deg"] = {-720, 720};
  EXPECT_NO_THROW(parse_recipe(j, "r.json"));
  j["gravity_mps2"] = 9.9;
  j["capture"]["samples"] = 100000;
  EXPECT_NO_THROW(parse_recipe(j, "r.json"));
  j["capture"]["samples"] = 100001;
  j["capture"]["rate_hz"] = 1000.5;
  j["gravity_mps2"] = 9.69;
  EXPECT_EQ(issues_of([&] { parse_recipe(j, "r.json"); }).size(), 3u);
}

TEST(RecipeParser, CollectsAllErrorsOfAFile) {
  json j = small_recipe();
  j["devices"][0]["model"] = 9250;
  j["devices"].push_back({{"id", "mpu"}, {"model", "lsm9ds1"}, {"bus", "i2c-1"}, {"address", "0x6a"}, {"adress", 1}});
  j["capture"]["rate_hz"] = -5;
  j["limits"]["g_norm_std_max_mps2"] = "0.5";
  j["segments"][1]["angles_deg"] = {0, 1000};
  auto issues = issues_of([&] { parse_recipe(j, "r.json"); });
  EXPECT_EQ(issues, (std::vector<PointerMessage>{
                        {"/devices/0/model", "expected \"mpu9250\" or \"lsm9ds1\", found 9250"},
                        {"/devices/1/adress", "unknown key; did you mean \"address\"?"},
                        {"/segments/1/angles_deg/1", "expected a number ≥ -720 and ≤ 720, found 1000"},
                        {"/capture/rate_hz", "expected a number ≥ 1 and ≤ 1000, found -5"},
                        {"/limits/g_norm_std_max_mps2", "expected a number > 0 and ≤ 100, found \"0.5\""},
                    }));
}

TEST(RecipeParser, UnknownKeysAtEveryLevelWithDidYouMean) {
  json j = small_recipe();
  j["gravity"] = 9.81;        // unit suffix missing
  j["segments"][0]["axs"] = "Z";
  j["limits"]["g_norm_std_max"] = 1;
  j["colour"] = "blue";       // nothing close
  auto issues = issues_of([&] { parse_recipe(j, "r.json"); });
  EXPECT_EQ(issues, (std::vector<PointerMessage>{
                        {"/colour", "unknown key; expected one of \"$schema\", \"name\", \"devices\", \"gravity_mps2\", "
        "\"gravity_u_mps2\", \"site\", "
                                    "\"segments\", \"capture\", \"limits\", \"calibration\", \"spec\", \"offset_stops\", \"dut\" or \"retest\""},
                        {"/gravity", "unknown key; did you mean \"gravity_mps2\"?"},
                        {"/segments/0/axs", "unknown key; did you mean \"axis\"?"},
                        {"/limits/g_norm_std_max", "unknown key; did you mean \"g_norm_std_max_mps2\"?"},
                    }));
}

TEST(RecipeParser, OffsetStopsMustNameAScheduledStop) {
  json j = small_recipe();
  j["segments"] = {{{"axis", "Z"}, {"angles_deg", {0, 90}}}};
  j["offset_stops"] = {{"y", {{"segment", "Y"}, {"angle_deg", 0}}},
                       {"z", {{"segment", "Z"}, {"angle_deg", 45}}},
                       {"w", {{"segment", "Z"}, {"angle_deg", 0}}}};
  EXPECT_EQ(issues_of([&] { parse_recipe(j, "r.json"); }),
            (std::vector<PointerMessage>{
                {"/offset_stops/w", "unknown key; did you mean \"x\"?"},
                {"/offset_stops/y/segment", "no segment sweeps axis \"Y\" in /segments"},
                {"/offset_stops/z/angle_deg",
                 "expected an angle of the Z segment's schedule, found 45 (not a stop of that segment)"}}));
}

TEST(RecipeParser, WrongTypesOfContainers) {
  EXPECT_EQ(issues_of([] { parse_recipe(json::array(), "r.json"); }),
            (std::vector<PointerMessage>{{"", "expected an object, found an empty array"}}));
  json j = small_recipe();
  j["devices"] = json::object();
  j["capture"] = 5;
  j["segments"][0] = "Z";
  EXPECT_EQ(issues_of([&] { parse_recipe(j, "r.json"); }),
            (std::vector<PointerMessage>{{"/devices", "expected a non-empty array of devices, found an empty object"},
                                         {"/segments/0", "expected an object, found \"Z\""},
                                         {"/capture", "expected an object, found 5"}}));
}

TEST(RecipeParser, MissingRequiredKeysAreAllReported) {
  auto issues = issues_of([] { parse_recipe(json::object(), "r.json"); });
  std::vector<std::string> pointers;
  for (const auto& [p, m] : issues) pointers.push_back(p);
  EXPECT_EQ(pointers, (std::vector<std::string>{"/devices", "/gravity_mps2", "/segments", "/capture", "/limits"}));
  for (const auto& [p, m] : issues) EXPECT_EQ(m.rfind("required key missing; expected ", 0), 0u) << m;
}

TEST(LoadRecipe, MissingFileNamesThePath) {
  const std::string path = source_path("fixtures/recipes/no_such_recipe.json");
  try {
    load_recipe(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open (No such file or directory)");
  }
}

TEST(LoadRecipe, InvalidJsonGivesLineAndColumn) {
  const std::string path = ::testing::TempDir() + "/tr_bad.json";
  std::ofstream(path) << "{\n  \"a\": 1,\n  \"b\": [1, 2,,]\n}\n";
  try {
    load_recipe(path);
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].file, path);
    EXPECT_EQ(e.issues()[0].message.rfind("not valid JSON at line 3, column 14: ", 0), 0u) << e.issues()[0].message;
  }
}

TEST(LoadRecipe, DuplicateKeysInNestedArraysAreLocated) {
  const std::string path = ::testing::TempDir() + "/tr_dup.json";
  std::ofstream(path) << R"({"segments": [{"axis": "Z"}, {"axis": "Z", "angles_deg": [1, 2], "axis": "Y"}], "x": {"y": [[], {"k": 1, "k": 2}]}})";
  EXPECT_EQ(issues_of([&] { load_recipe(path); }),
            (std::vector<PointerMessage>{{"/segments/1/axis", "duplicate key (the JSON holds it twice)"},
                                         {"/x/y/1/k", "duplicate key (the JSON holds it twice)"}}));
}

TEST(RecipeParser, DuplicateStopsInASegmentAreRejected) {
  json j = small_recipe();
  j["segments"][0]["angles_deg"] = {0, 90, 180, 90.0000000001, 0, 360, 90.001};
  j["segments"][1]["angles_deg"] = {0, 90, 0};
  // 0 and 360, and 90 and 90.001, are different stops; only repeats within 1e-9° are duplicates,
  // each shown as written and named against the first index of its angle.
  EXPECT_EQ(issues_of([&] { parse_recipe(j, "r.json"); }),
            (std::vector<PointerMessage>{
                {"/segments/0/angles_deg/3",
                 "duplicate stop 90.0000000001 (already at index 1); every stop is measured once"},
                {"/segments/0/angles_deg/4", "duplicate stop 0 (already at index 0); every stop is measured once"},
                {"/segments/1/angles_deg/2", "duplicate stop 0 (already at index 0); every stop is measured once"},
            }));
  // The index is the one written in the file, also when an earlier angle was invalid.
  j = small_recipe();
  j["segments"][0]["angles_deg"] = {"x", 45, -45, 45};
  EXPECT_EQ(issues_of([&] { parse_recipe(j, "r.json"); }),
            (std::vector<PointerMessage>{
                {"/segments/0/angles_deg/0", "expected a number ≥ -720 and ≤ 720, found \"x\""},
                {"/segments/0/angles_deg/3", "duplicate stop 45 (already at index 1); every stop is measured once"},
            }));
  // The same angle in two segments is fine (different axes).
  j = small_recipe();
  j["segments"][0]["angles_deg"] = {0, 90};
  j["segments"][1]["angles_deg"] = {0, 90};
  EXPECT_NO_THROW(parse_recipe(j, "r.json"));
}

TEST(RecipeParser, NameMustBeAFolderName) {
  const std::string what = "expected a name of letters, digits, '.', '_' or '-' (used as a folder name), found ";
  for (const std::string& good : std::vector<std::string>{"a", "paper_procedure", "EOL-8dut.v2", "...", ".hidden", std::string(64, 'n')}) {
    json j = small_recipe();
    j["name"] = good;
    EXPECT_EQ(parse_recipe(j, "r.json").name, good);
  }
  for (const auto& [bad, shown] : std::vector<std::pair<std::string, std::string>>{
           {"x/../y", "\"x/../y\""}, {"..", "\"..\""}, {".", "\".\""}, {"", "\"\""}, {"a b", "\"a b\""},
           {"a\\b", "\"a\\\\b\""}, {"/abs", "\"/abs\""}, {"µ", "\"µ\""},
           {std::string(65, 'n'), "\"" + std::string(39, 'n') + "…"}}) {
    json j = small_recipe();
    j["name"] = bad;
    EXPECT_EQ(issues_of([&] { parse_recipe(j, "r.json"); }), (std::vector<PointerMessage>{{"/name", what + shown}}))
        << bad;
  }
  json j = small_recipe();
  j["name"] = 5;
  EXPECT_EQ(issues_of([&] { parse_recipe(j, "r.json"); }),
            (std::vector<PointerMessage>{{"/name", "expected a string, found 5"}}));
}

TEST(RecipeParser, SpecDefaultsToTheDatasheetAndTheFit) {
  const Recipe r = parse_recipe(small_recipe(), "r.json");
  EXPECT_EQ(r.spec.method, ParameterMethod::fit);
  EXPECT_DOUBLE_EQ(r.spec.noise_k, 2.0);
  EXPECT_FALSE(r.spec.mpu9250.bias_tol_mg);
  EXPECT_FALSE(r.spec.lsm9ds1.noise_density_ug_rthz);
}

TEST(RecipeParser, SpecOverridesPerModelAndAxis) {
  json j = small_recipe();
  j["spec"] = json::parse(R"({"method": "pairs", "noise_k": 3,
                               "mpu9250": {"bias_tol_mg": [40, 40, 60], "sensitivity_tol_pct": [2, 2, 2]},
                               "lsm9ds1": {"noise_density_ug_rthz": [150, 150, 180]}})");
  const Recipe r = parse_recipe(j, "r.json");
  EXPECT_EQ(r.spec.method, ParameterMethod::pairs);
  EXPECT_DOUBLE_EQ(r.spec.noise_k, 3.0);
  ASSERT_TRUE(r.spec.mpu9250.bias_tol_mg);
  EXPECT_EQ(*r.spec.mpu9250.bias_tol_mg, (std::array<double, 3>{40, 40, 60}));
  EXPECT_EQ(*r.spec.mpu9250.sensitivity_tol_pct, (std::array<double, 3>{2, 2, 2}));
  EXPECT_FALSE(r.spec.mpu9250.noise_density_ug_rthz);
  EXPECT_EQ(*r.spec.lsm9ds1.noise_density_ug_rthz, (std::array<double, 3>{150, 150, 180}));
  EXPECT_FALSE(r.spec.lsm9ds1.bias_tol_mg);
}

TEST(RecipeParser, SpecMistakesAreNamed) {
  json j = small_recipe();
  j["spec"] = json::parse(R"({"methd": "fit", "mpu9250": {"bias_tol_mg": [60, 60]}})");
  const auto issues = issues_of([&] { parse_recipe(j, "r.json"); });
  ASSERT_EQ(issues.size(), 2u);
  bool misspelt = false, short_vec = false;
  for (const auto& [ptr, msg] : issues) {
    misspelt |= ptr == "/spec/methd" && msg.find("did you mean \"method\"") != std::string::npos;
    short_vec |= ptr == "/spec/mpu9250/bias_tol_mg";
  }
  EXPECT_TRUE(misspelt && short_vec) << issues[0].first << ": " << issues[0].second << " / " << issues[1].first;
}

// Local gravity from the site: WGS84 normal gravity with the height correction.
TEST(RecipeGravity, WarsawFromItsSite) {
  json j = small_recipe();
  j.erase("gravity_mps2");
  j["site"] = {{"latitude_deg", 52.23}, {"height_m", 110}};
  const Recipe r = parse_recipe(j, "warsaw.json");
  EXPECT_NEAR(r.gravity_mps2, 9.8123, 0.0002);
  EXPECT_EQ(r.gravity_source, GravitySource::somigliana);
  EXPECT_DOUBLE_EQ(r.gravity_u_mps2, 3e-4);
  ASSERT_TRUE(r.site);
  EXPECT_DOUBLE_EQ(r.site->latitude_deg, 52.23);
}

TEST(RecipeGravity, NormalGravityAtReferencePoints) {
  // TR8350.2: γe = 9.7803253359 at the equator, γp = 9.8321849378 at the poles; the free-air gradient
  // near the ground is ≈ 3.086e-6 s⁻² at mid latitudes.
  EXPECT_NEAR(somigliana_gravity_mps2(0, 0), 9.7803253359, 1e-9);
  EXPECT_NEAR(somigliana_gravity_mps2(90, 0), 9.8321849378, 1e-9);
  EXPECT_NEAR(somigliana_gravity_mps2(-90, 0), 9.8321849378, 1e-9);
  EXPECT_NEAR((somigliana_gravity_mps2(45, 0) - somigliana_gravity_mps2(45, 1000)) / 1000, 3.086e-6, 0.003e-6);
}

TEST(RecipeGravity, RecipeFigureWithItsUncertainty) {
  json j = small_recipe();
  j["gravity_u_mps2"] = 2e-5;
  const Recipe r = parse_recipe(j, "g.json");
  EXPECT_DOUBLE_EQ(r.gravity_mps2, 9.8123);
  EXPECT_EQ(r.gravity_source, GravitySource::recipe);
  EXPECT_DOUBLE_EQ(r.gravity_u_mps2, 2e-5);
  EXPECT_FALSE(r.site);
}

TEST(RecipeGravity, ExactlyOneOfGravityAndSite) {
  auto issues_of = [](const json& j) {
    try {
      parse_recipe(j, "g.json");
    } catch (const ConfigError& e) {
      return e.issues();
    }
    return std::vector<ConfigIssue>{};
  };
  json both = small_recipe();
  both["site"] = {{"latitude_deg", 52.23}, {"height_m", 110}};
  auto is = issues_of(both);
  ASSERT_EQ(is.size(), 1u);
  EXPECT_EQ(is[0].pointer, "/site");
  EXPECT_NE(is[0].message.find("either gravity_mps2 or site"), std::string::npos) << is[0].message;

  json neither = small_recipe();
  neither.erase("gravity_mps2");
  is = issues_of(neither);
  ASSERT_EQ(is.size(), 1u);
  EXPECT_EQ(is[0].pointer, "/gravity_mps2");
  EXPECT_NE(is[0].message.find("required key missing"), std::string::npos);

  json u_with_site = neither;
  u_with_site["site"] = {{"latitude_deg", 52.23}, {"height_m", 110}};
  u_with_site["gravity_u_mps2"] = 1e-5;
  is = issues_of(u_with_site);
  ASSERT_EQ(is.size(), 1u);
  EXPECT_EQ(is[0].pointer, "/gravity_u_mps2");

  json bad_lat = neither;
  bad_lat["site"] = {{"latitude_deg", 91}, {"height_m", 110}};
  is = issues_of(bad_lat);
  ASSERT_EQ(is.size(), 1u);
  EXPECT_EQ(is[0].pointer, "/site/latitude_deg");
}

TEST(RecipeParser, CalibrationModelDefaultsToCrossTermsAndParses) {
  json j = small_recipe();
  j["segments"] = {{{"axis", "Z"}, {"angles_deg", fifteen_degree_stops()}}, {{"axis", "Y"}, {"angles_deg", fifteen_degree_stops()}}};
  EXPECT_EQ(parse_recipe(j, "r.json").calibration.model, CalibrationModel::bias_scale_cross);
  j["calibration"] = {{"model", "bias+scale"}};
  EXPECT_EQ(parse_recipe(j, "r.json").calibration.model, CalibrationModel::bias_scale);
  j["calibration"] = {{"model", "bias+scale+cross"}};
  EXPECT_EQ(parse_recipe(j, "r.json").calibration.model, CalibrationModel::bias_scale_cross);
  j["spec"] = {{"mpu9250", {{"cross_axis_tol_pct", 1.5}}}};
  const Recipe r = parse_recipe(j, "r.json");
  EXPECT_DOUBLE_EQ(*r.spec.mpu9250.cross_axis_tol_pct, 1.5);
  EXPECT_FALSE(r.spec.lsm9ds1.cross_axis_tol_pct.has_value());
  j["spec"] = {{"lsm9ds1", {{"cross_axis_tol_pct", 0}}}};
  EXPECT_EQ(issues_of([&] { parse_recipe(j, "r.json"); }),
            (std::vector<PointerMessage>{
                {"/spec/lsm9ds1/cross_axis_tol_pct", "expected a number > 0 and ≤ 20, found 0"}}));
}

TEST(RecipeParser, NineParameterModelIsRefusedAsUnobservable) {
  json j = small_recipe();
  j["segments"] = {{{"axis", "Z"}, {"angles_deg", fifteen_degree_stops()}}, {{"axis", "Y"}, {"angles_deg", fifteen_degree_stops()}}};
  j["calibration"] = {{"model", "bias+scale+cross+yz"}};
  const auto issues = issues_of([&] { parse_recipe(j, "r.json"); });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].first, "/calibration/model");
  EXPECT_NE(issues[0].second.find("f_y·f_z = 0 at every stop"), std::string::npos) << issues[0].second;
  EXPECT_NE(issues[0].second.find("9 parameters"), std::string::npos) << issues[0].second;
  j["calibration"] = {{"model", "full"}};
  EXPECT_EQ(issues_of([&] { parse_recipe(j, "r.json"); })[0].first, "/calibration/model");
  j["calibration"] = {{"modle", "bias+scale"}};
  EXPECT_EQ(issues_of([&] { parse_recipe(j, "r.json"); })[0].second, "unknown key; did you mean \"model\"?");
}

// With an X sweep (gravity in the y–z plane) the y–z term is observable and the nine-parameter
// model allowed; it still needs stops between the axes in every sweep. "auto" parses as itself.
TEST(RecipeParser, NineParameterModelNeedsAnXSweep) {
  json j = small_recipe();
  j["segments"] = {{{"axis", "Z"}, {"angles_deg", fifteen_degree_stops()}},
                   {{"axis", "Y"}, {"angles_deg", fifteen_degree_stops()}},
                   {{"axis", "X"}, {"angles_deg", fifteen_degree_stops()}}};
  j["calibration"] = {{"model", "bias+scale+cross+yz"}};
  auto r = parse_recipe(j, "r.json");
  EXPECT_EQ(r.calibration.model, CalibrationModel::bias_scale_cross_yz);
  ASSERT_EQ(r.segments.size(), 3u);
  EXPECT_EQ(r.segments[2].axis, SweepAxis::X);
  j["calibration"] = {{"model", "auto"}};
  EXPECT_EQ(parse_recipe(j, "r.json").calibration.model, CalibrationModel::automatic);
  // An X sweep at multiples of 90° only: no stop puts gravity between y and z.
  j["segments"][2]["angles_deg"] = {0, 90, 180, 270};
  j["calibration"] = {{"model", "bias+scale+cross+yz"}};
  auto issues = issues_of([&] { parse_recipe(j, "r.json"); });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_NE(issues[0].second.find("the X sweep has no stop at least 10° from every multiple of 90° (the y–z term"),
            std::string::npos)
      << issues[0].second;
  // Z and X only: bias and scale determined, not the x–z term: the default falls back to six.
  {
    json zx = small_recipe();
    zx["segments"] = {{{"axis", "Z"}, {"angles_deg", fifteen_degree_stops()}},
                      {{"axis", "X"}, {"angles_deg", fifteen_degree_stops()}}};
    EXPECT_EQ(parse_recipe(zx, "r.json").calibration.model, CalibrationModel::bias_scale);
  }
  // An offset stop may name the X segment; a fourth segment is one too many.
  j["offset_stops"] = {{"y", {{"segment", "X"}, {"angle_deg", 0}}}};
  j["calibration"] = {{"model", "auto"}};
  r = parse_recipe(j, "r.json");
  ASSERT_TRUE(r.offset_stops[1]);
  EXPECT_EQ(r.offset_stops[1]->segment, SweepAxis::X);
  j["segments"].push_back({{"axis", "Z"}, {"angles_deg", {0, 90}}});
  issues = issues_of([&] { parse_recipe(j, "r.json"); });
  std::set<std::string> where;
  for (const auto& i : issues) where.insert(i.first);
  EXPECT_TRUE(where.count("/segments/3/axis")) << issues.size();  // Z already swept
}

TEST(RecipeParser, CrossTermModelNeedsStopsBetweenTheAxes) {
  // Z and Y sweeps at multiples of 90° only: f_x·f_y = f_x·f_z = 0 at every stop.
  json j = small_recipe();
  j["segments"] = {{{"axis", "Z"}, {"angles_deg", {0, 90, 180, 270, 360, 450}}},
                   {{"axis", "Y"}, {"angles_deg", {0, 90, 180, 270, 360, 450}}}};
  // The default model falls back to six parameters on such a schedule; asked for, it is an error.
  EXPECT_EQ(parse_recipe(j, "r.json").calibration.model, CalibrationModel::bias_scale);
  j["calibration"] = {{"model", "bias+scale+cross"}};
  auto issues = issues_of([&] { parse_recipe(j, "r.json"); });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].first, "/calibration/model");
  EXPECT_NE(issues[0].second.find("the Z sweep has no stop at least 10°"), std::string::npos) << issues[0].second;
  EXPECT_NE(issues[0].second.find("the Y sweep has no stop"), std::string::npos) << issues[0].second;
  EXPECT_NE(issues[0].second.find("\"bias+scale\""), std::string::npos) << issues[0].second;
  j["calibration"] = {{"model", "bias+scale"}};
  EXPECT_NO_THROW(parse_recipe(j, "r.json"));
  // One plane only: no fit at all, which the report explains; not a recipe error.
  j = small_recipe();
  EXPECT_NO_THROW(parse_recipe(j, "r.json"));
  // Off-axis stops in both sweeps but too few stops for 8 parameters.
  j["segments"] = {{{"axis", "Z"}, {"angles_deg", {0, 45, 90, 180}}}, {{"axis", "Y"}, {"angles_deg", {0, 45, 90, 180}}}};
  j["calibration"] = {{"model", "bias+scale+cross"}};
  issues = issues_of([&] { parse_recipe(j, "r.json"); });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].first, "/calibration/model");
  EXPECT_NE(issues[0].second.find("8 stops for 8 parameters (needs at least 10)"), std::string::npos) << issues[0].second;
}
