// SPC of one check's values (quality/spc.hpp), against figures worked out by hand below.
#include <gtest/gtest.h>

#include <cmath>

#include "quality/spc.hpp"

using namespace tr::quality;

namespace {
// x = 1 3 2 4 5: mean 3; squares 4 0 1 1 4 -> std = sqrt(10/4); moving ranges 2 1 2 1 -> MR̄ 1.5,
// sigma_within = 1.5/1.128.
const std::vector<double> kX = {1, 3, 2, 4, 5};
constexpr double kSw = 1.5 / 1.128;
}  // namespace

TEST(Spc, MeanStdAndIMrChart) {
  const auto r = compute_spc(kX, {});
  EXPECT_EQ(r.n, 5u);
  EXPECT_DOUBLE_EQ(r.mean, 3.0);
  EXPECT_DOUBLE_EQ(r.std, std::sqrt(2.5));
  EXPECT_DOUBLE_EQ(r.mr_bar, 1.5);
  EXPECT_DOUBLE_EQ(r.sigma_within, kSw);
  EXPECT_DOUBLE_EQ(r.i_cl, 3.0);
  EXPECT_DOUBLE_EQ(r.i_ucl, 3.0 + 2.66 * 1.5);  // 6.99
  EXPECT_DOUBLE_EQ(r.i_lcl, 3.0 - 2.66 * 1.5);  // -0.99
  EXPECT_DOUBLE_EQ(r.mr_cl, 1.5);
  EXPECT_DOUBLE_EQ(r.mr_ucl, 3.267 * 1.5);      // 4.9005
  EXPECT_EQ(r.mr_lcl, 0.0);
  EXPECT_FALSE(r.cp);  // no limits: no capability
  EXPECT_FALSE(r.cpk);
  EXPECT_EQ(r.cpk_side, "");
  EXPECT_TRUE(r.rule1.empty());
  EXPECT_TRUE(r.rule4.empty());
}

TEST(Spc, CpCpkPpPpkAgainstTwoSidedLimits) {
  // Limits 0 .. 9: Cp = 9 / (6·1.5/1.128) = 1.128; Cpk = min(9-3, 3-0) / (3·σw) = 1.128 · 3/4.5 = 0.752;
  // Pp = 9 / (6·sqrt(2.5)) = 0.948683; Ppk = 3 / (3·sqrt(2.5)) = 0.632456.
  const auto r = compute_spc(kX, {0.0, 9.0});
  EXPECT_NEAR(*r.cp, 1.128, 1e-12);
  EXPECT_NEAR(*r.cpk, 0.752, 1e-12);
  EXPECT_NEAR(*r.pp, 0.9486832980505138, 1e-12);
  EXPECT_NEAR(*r.ppk, 0.6324555320336759, 1e-12);
  EXPECT_EQ(r.cpk_side, "both");
}

TEST(Spc, OneSidedLimitGivesCpkOnThatSideOnly) {
  // "<=" 9: Cpu = (9 - 3) / (3·σw) = 1.504; no Cp.
  const auto up = compute_spc(kX, {std::nullopt, 9.0});
  EXPECT_FALSE(up.cp);
  EXPECT_FALSE(up.pp);
  EXPECT_NEAR(*up.cpk, 1.504, 1e-12);
  EXPECT_NEAR(*up.ppk, 6.0 / (3 * std::sqrt(2.5)), 1e-12);
  EXPECT_EQ(up.cpk_side, "upper");
  // ">=" 0: Cpl = (3 - 0) / (3·σw) = 0.752.
  const auto low = compute_spc(kX, {0.0, std::nullopt});
  EXPECT_FALSE(low.cp);
  EXPECT_NEAR(*low.cpk, 0.752, 1e-12);
  EXPECT_EQ(low.cpk_side, "lower");
}

TEST(Spc, Rule1FlagsPointsBeyondThreeSigmaAndRule4TheEighthInARow) {
  // Nine 0s, then 10: mean 1, MR̄ = 10/9, UCL = 1 + 2.66·10/9 = 3.956 -> the 10 (index 9) above.
  // The nine 0s are all below the mean: the 8th and 9th (indexes 7 and 8) break rule 4.
  std::vector<double> x(9, 0.0);
  x.push_back(10);
  const auto r = compute_spc(x, {});
  EXPECT_DOUBLE_EQ(r.i_ucl, 1 + 2.66 * 10 / 9);
  ASSERT_EQ(r.rule1.size(), 1u);
  EXPECT_EQ(r.rule1[0].index, 9u);
  EXPECT_EQ(r.rule1[0].side, Side::above);
  ASSERT_EQ(r.rule4.size(), 2u);
  EXPECT_EQ(r.rule4[0].index, 7u);
  EXPECT_EQ(r.rule4[1].index, 8u);
  EXPECT_EQ(r.rule4[0].side, Side::below);
}

TEST(Spc, Rule4NeedsEightAndAPointOnTheCentreEndsTheRun) {
  // Eight 1s then -8: mean 0; run of 8 above -> index 7. MR̄ = 9/8, LCL = -2.66·9/8 = -2.9925 -> -8 below.
  std::vector<double> x(8, 1.0);
  x.push_back(-8);
  const auto r = compute_spc(x, {});
  EXPECT_DOUBLE_EQ(r.mean, 0.0);
  ASSERT_EQ(r.rule4.size(), 1u);
  EXPECT_EQ(r.rule4[0].index, 7u);
  EXPECT_EQ(r.rule4[0].side, Side::above);
  ASSERT_EQ(r.rule1.size(), 1u);
  EXPECT_EQ(r.rule1[0].index, 8u);
  EXPECT_EQ(r.rule1[0].side, Side::below);
  // 7 above, one on the centre line (mean stays 0), 7 above, then -14: no run reaches 8.
  std::vector<double> y(7, 1.0);
  y.push_back(0);
  y.insert(y.end(), 7, 1.0);
  y.push_back(-14);
  const auto s = compute_spc(y, {});
  EXPECT_DOUBLE_EQ(s.mean, 0.0);
  EXPECT_TRUE(s.rule4.empty());
  // Without the centre point the run is 14 long: the 8th..14th (indexes 7..13) break rule 4.
  std::vector<double> z(14, 1.0);
  z.push_back(-14);
  EXPECT_EQ(compute_spc(z, {}).rule4.size(), 7u);
}

TEST(Spc, ConstantValuesHaveNoCapabilityAndFewerThanTwoAreRefused) {
  const auto r = compute_spc({2, 2, 2}, {0.0, 4.0});
  EXPECT_EQ(r.std, 0.0);
  EXPECT_EQ(r.mr_bar, 0.0);
  EXPECT_FALSE(r.cp);
  EXPECT_FALSE(r.cpk);
  EXPECT_TRUE(r.rule1.empty());
  EXPECT_TRUE(r.rule4.empty());
  EXPECT_THROW(compute_spc({1.0}, {}), std::invalid_argument);
  EXPECT_THROW(compute_spc({}, {}), std::invalid_argument);
}
