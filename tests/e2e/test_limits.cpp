// The limit derivation behind `tumblerig limits` (station/limit_derivation.hpp) on the simulated rig.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "config/recipe_parser.hpp"
#include "e2e_support.hpp"
#include "station/limit_derivation.hpp"
#include "station/population.hpp"

using namespace tr;

TEST(LimitMath, RoundsUpToTwoSignificantFigures) {
  EXPECT_DOUBLE_EQ(station::round_up_2sig(0.3658), 0.37);
  EXPECT_DOUBLE_EQ(station::round_up_2sig(0.40), 0.40);
  EXPECT_DOUBLE_EQ(station::round_up_2sig(0.9147), 0.92);
  EXPECT_DOUBLE_EQ(station::round_up_2sig(1.234), 1.3);
  EXPECT_DOUBLE_EQ(station::round_up_2sig(0.0123), 0.013);
}

TEST(LimitMath, ClopperPearsonUpperBound) {
  // k = 0: the exact bound is 1 − 0.05^(1/n) (≈ 3/n, the rule of three).
  EXPECT_NEAR(station::binomial_upper_bound(0, 200, 0.95), 1 - std::pow(0.05, 1.0 / 200), 1e-9);
  // k = 1 of 100: tabulated one-sided 95 % upper bound 0.0466.
  EXPECT_NEAR(station::binomial_upper_bound(1, 100, 0.95), 0.0466, 5e-4);
  EXPECT_DOUBLE_EQ(station::binomial_upper_bound(5, 5, 0.95), 1.0);
}

TEST(Population, InSpecDrawsStayInsideTheRecipeSpecification) {
  const auto recipe = config::load_recipe(std::string(TUMBLERIG_SOURCE_DIR) + "/fixtures/recipes/eol_8dut.json");
  for (uint64_t i = 0; i < 500; ++i) {
    const auto p = station::draw_in_spec(config::ChipModel::mpu9250, recipe.spec, 7, i);
    EXPECT_LE(std::abs(p.device.bias_mps2[0]), 60 * 9.80665e-3);
    EXPECT_LE(std::abs(p.device.bias_mps2[2]), 80 * 9.80665e-3);
    for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(p.device.scale_factor[k] - 1), 0.03);
  }
  // Reproducible part by part.
  const auto a = station::draw_in_spec(config::ChipModel::lsm9ds1, recipe.spec, 7, 42);
  const auto b = station::draw_in_spec(config::ChipModel::lsm9ds1, recipe.spec, 7, 42);
  EXPECT_EQ(a.device.bias_mps2, b.device.bias_mps2);
  // A corner sits at 99 % of the tolerance with its bits' signs.
  const auto c = station::draw_in_spec(config::ChipModel::mpu9250, recipe.spec, 7, 0, 0b101001);
  EXPECT_NEAR(c.device.scale_factor[0], 1.0297, 1e-9);
  EXPECT_NEAR(c.device.scale_factor[1], 1 - 0.0297, 1e-9);
  EXPECT_NEAR(c.device.bias_mps2[0], 0.99 * 60 * 9.80665e-3, 1e-12);
  EXPECT_NEAR(c.device.bias_mps2[2], 0.99 * 80 * 9.80665e-3, 1e-12);
}

TEST(LimitDerivation, ProposesLimitsAboveEveryInSpecPart) {
  const auto recipe = config::load_recipe(std::string(TUMBLERIG_SOURCE_DIR) + "/fixtures/recipes/eol_8dut.json");
  const auto dir = e2e::fresh_dir("limits");
  const auto d = station::derive_limits(recipe, 20, 0.001, 11, dir.string());
  ASSERT_EQ(d.limits.size(), 2u);
  EXPECT_EQ(d.rig_errors, 0);
  for (const auto& L : d.limits) {
    SCOPED_TRACE(L.check);
    ASSERT_EQ(L.models.size(), 2u);
    EXPECT_EQ(L.parts, 40);
    double worst = 0;  // the limit applies to every model of the recipe
    for (const auto& [model, m] : L.models) {
      EXPECT_EQ(m.parts, 20);
      EXPECT_GE(L.proposed, m.max) << model;
      EXPECT_GE(L.proposed, m.corner_max) << model;
      EXPECT_GT(m.p50, 0.05) << model;  // in-spec parts do spread |g|: the statistic is not trivially small
      worst = std::max({worst, m.max, m.corner_max});
    }
    EXPECT_LE(L.proposed, 1.02 * worst + 0.01);  // rounded up to two figures, not padded
    EXPECT_GT(L.current_frr_upper95, 0.0);
  }
}
