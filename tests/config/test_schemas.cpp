// The generated schemas keep the contract keys tools and editors rely on. Whether they accept the
// fixtures and reject the invalid examples is checked by an independent validator
// (check_schemas.py, python3-jsonschema); whether they are current, by tumblerig_gen --check.
#include <gtest/gtest.h>

#include "config/json_reader.hpp"
#include "test_helpers.hpp"

using namespace tr::config;
using namespace tr::config::testing;
using nlohmann::json;

namespace {
json load_schema(const std::string& name) { return load_json_file(source_path("config/schemas/" + name)); }
}  // namespace

TEST(Schemas, RecipeSchemaPinsTheContractKeys) {
  const json s = load_schema("recipe.schema.json");
  EXPECT_EQ(s.at("required"), json({"devices", "segments", "capture", "limits"}));
  // and exactly one of gravity_mps2 (the recipe's g) and site (normal gravity computed from it)
  EXPECT_EQ(s.at("oneOf").at(0).at("required"), json({"gravity_mps2"}));
  EXPECT_EQ(s.at("oneOf").at(1).at("required"), json({"site"}));
  EXPECT_EQ(s.at("$defs").at("capture").at("required"), json({"samples", "rate_hz"}));
  EXPECT_EQ(s.at("$defs").at("limits").at("required"), json({"g_norm_std_max_mps2", "g_norm_corrected_std_max_mps2"}));
  EXPECT_EQ(s.at("$defs").at("device").at("required"), json({"id", "model", "bus", "address"}));
  const json r = load_schema("rig.schema.json");
  const json& sim = r.at("$defs").at("sim_rig").at("properties");
  for (const char* k : {"kind", "seed", "gravity_mps2", "devices", "table", "changeover", "flip", "sim"})
    EXPECT_TRUE(sim.contains(k)) << k;
  const json& dev = r.at("$defs").at("sim_device").at("properties");
  for (const char* k : {"bus", "address", "model", "bias_mps2", "scale_factor", "noise_ug_per_rthz",
                        "misalignment_deg", "cross_axis", "absent", "who_am_i"})
    EXPECT_TRUE(dev.contains(k)) << k;
}
