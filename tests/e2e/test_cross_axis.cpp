// Cross-axis sensitivity on the simulated rig: the eight-parameter fit sees the non-orthogonality
// of the x–y and x–z sensing axes, and cross_axis_xy|xz judge it against the datasheet's ±2 %.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <spdlog/fmt/fmt.h>

#include "e2e_support.hpp"
#include "sequencer/record_json.hpp"

using namespace tr;

namespace {

config::Recipe two_dut_recipe() {
  auto r = config::load_recipe(e2e::fixture("recipes/eol_8dut.json"));
  r.devices = {r.devices[0], r.devices[4]};  // dut1 mpu9250 i2c-1 0x68, dut5 lsm9ds1 i2c-1 0x6a
  return r;
}

config::SimDeviceConfig sim_dev(const config::DeviceSpec& d) {
  config::SimDeviceConfig s;
  s.bus = d.bus;
  s.address = d.address;
  s.model = d.model;
  return s;
}

config::RigConfig rig_with(const config::SimDeviceConfig& mpu, const config::SimDeviceConfig& lsm, uint64_t seed = 1) {
  auto rig = config::default_sim_rig();
  rig.sim.devices_from_recipe = false;
  rig.sim.devices = {mpu, lsm};
  rig.sim.seed = seed;
  return rig;
}

using e2e::check;
using e2e::failed;
using e2e::messages;

// Cosine between sensing directions i and j of diag(s)·(I + C) (the misalignment rotation keeps it).
double true_cosine(const config::SimDeviceConfig& d, int i, int j) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  const auto& c = d.cross_axis_pct;
  a(0, 1) = c[0] / 100, a(0, 2) = c[1] / 100, a(1, 0) = c[2] / 100;
  a(1, 2) = c[3] / 100, a(2, 0) = c[4] / 100, a(2, 1) = c[5] / 100;
  return a.row(i).dot(a.row(j)) / (a.row(i).norm() * a.row(j).norm());
}

}  // namespace

// 3 % x–y non-orthogonality: cross_axis_xy FAILs, and nothing about bias or sensitivity does.
TEST(CrossAxis, ThreePercentXYFailsCrossAxisXYOnly) {
  const auto recipe = two_dut_recipe();
  auto mpu = sim_dev(recipe.devices[0]);
  auto lsm = sim_dev(recipe.devices[1]);
  mpu.cross_axis_pct = {3, 0, 0, 0, 0, 0};
  mpu.bias_mps2 = {0.2, -0.3, 0.25};
  mpu.scale_factor = {1.01, 0.99, 1.005};
  lsm.cross_axis_pct = {0, 3, 0, 0, 0, 0};  // x–z on the other part
  const auto run = e2e::screen(recipe, rig_with(mpu, lsm), "xaxis-3pct");
  const auto& dm = run.report.devices[0];
  const auto& dl = run.report.devices[1];
  EXPECT_EQ(dm.outcome, sequencer::Outcome::fail);
  EXPECT_EQ(run.report.outcome, sequencer::Outcome::fail);  // not a rig ERROR
  // The rig check corrects each DUT by its full model: the 3 % part fakes no table error (by
  // (m − b) ./ s alone it would read up to c/2 rad = 0.86° off).
  ASSERT_TRUE(run.report.rig_check);
  EXPECT_TRUE(run.report.rig_check->passed);
  EXPECT_LT(run.report.rig_check->max_abs_error_deg, 0.1);
  EXPECT_EQ(failed(dm), (std::set<std::string>{"cross_axis_xy"})) << messages(dm);
  EXPECT_EQ(failed(dl), (std::set<std::string>{"cross_axis_xz"})) << messages(dl);
  const auto& c = check(dm, "cross_axis_xy");
  EXPECT_NEAR(c.value, 100 * true_cosine(mpu, 0, 1), 2 * c.u + 0.01);
  EXPECT_EQ(c.units, "%");
  EXPECT_EQ(c.comparison, "in");
  ASSERT_TRUE(c.range);
  EXPECT_EQ((*c.range)[0], -2);
  EXPECT_EQ((*c.range)[1], 2);
  EXPECT_NE(c.message.find(fmt::format("cross_axis_xy = {:+.2f} % (cosine between the x and y", c.value)), std::string::npos)
      << c.message;  // ≈ 3/√(1 + 0.03²) %, the value pinned above
  EXPECT_NE(c.message.find("limit ±2 %"), std::string::npos) << c.message;
  // Bias and scale still recovered with the cross term present.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(dm.calibration->fit.bias_mps2[k], mpu.bias_mps2[k], 2e-3);
    EXPECT_NEAR(dm.calibration->fit.scale_factor[k], mpu.scale_factor[k], 1e-3);
  }
  // The report carries the model and the cross terms with their u.
  const auto j = sequencer::to_json(run.report);
  const auto& cal = j["devices"][0]["calibration"];
  EXPECT_EQ(cal["model"], "bias+scale+cross");
  EXPECT_NEAR(cal["cross_axis_pct"]["xy"].get<double>(), 3.0, 0.05);
  EXPECT_NEAR(cal["cross_axis_pct"]["xz"].get<double>(), 0.0, 0.05);
  EXPECT_GT(cal["cross_axis_u_pct"]["xy"].get<double>(), 0.0);
}

// Every cross term at 90 % of ±2 % with opposite signs per pair (non-orthogonality within ±2 %):
// PASS on everything; the y–z terms (unobservable) change nothing.
TEST(CrossAxis, TermsAtNinetyPercentOfTolerancePass) {
  const auto recipe = two_dut_recipe();
  for (int sign : {+1, -1}) {
    auto mpu = sim_dev(recipe.devices[0]);
    auto lsm = sim_dev(recipe.devices[1]);
    const double t = 0.9 * 2 * sign;
    mpu.cross_axis_pct = {t, -t, 0, t, 0, -t};
    lsm.cross_axis_pct = {0, 0, -t, -t, t, t};
    const auto run = e2e::screen(recipe, rig_with(mpu, lsm), "xaxis-edge" + std::to_string(sign));
    for (const auto& d : run.report.devices) {
      const auto& sd = d.spec.model == config::ChipModel::mpu9250 ? mpu : lsm;
      EXPECT_EQ(d.outcome, sequencer::Outcome::pass) << d.spec.id << "\n" << messages(d);
      EXPECT_EQ(d.checks.size(), 2u * 2u + 3u + 11u + 6u);  // + self-test and stuck_*, saturation_*  // 2 paper checks per segment, 11 parameter checks
      for (int k = 0; k < 2; ++k) {
        const auto& c = check(d, k ? "cross_axis_xz" : "cross_axis_xy");
        EXPECT_NEAR(c.value, 100 * true_cosine(sd, 0, k + 1), 2 * c.u + 0.01) << c.message;
      }
    }
  }
}

// The six-parameter model: no cross checks, model named in the report; the 3 % part passes then
// (its bias and scale stay in tolerance), which is why the default fits the cross terms.
TEST(CrossAxis, SixParameterModelHasNoCrossChecks) {
  auto recipe = two_dut_recipe();
  recipe.calibration.model = config::CalibrationModel::bias_scale;
  auto mpu = sim_dev(recipe.devices[0]);
  auto lsm = sim_dev(recipe.devices[1]);
  mpu.cross_axis_pct = {3, 0, 0, 0, 0, 0};
  const auto run = e2e::screen(recipe, rig_with(mpu, lsm), "xaxis-six");
  for (const auto& d : run.report.devices) {
    EXPECT_EQ(d.checks.size(), 2u * 2u + 3u + 9u + 6u);  // + self-test and stuck_*, saturation_*
    for (const auto& c : d.checks) EXPECT_EQ(c.name.find("cross_axis"), std::string::npos);
  }
  const auto j = sequencer::to_json(run.report);
  EXPECT_EQ(j["devices"][0]["calibration"]["model"], "bias+scale");
  EXPECT_FALSE(j["devices"][0]["calibration"].contains("cross_axis_pct"));
  // The 8-parameter fit's residual on the same part is far below the 6-parameter one.
  auto r8 = recipe;
  r8.calibration.model = config::CalibrationModel::bias_scale_cross;
  const auto run8 = e2e::screen(r8, rig_with(mpu, lsm), "xaxis-eight");
  EXPECT_GT(run.report.devices[0].calibration->fit.residual_std_mps2,
            5 * run8.report.devices[0].calibration->fit.residual_std_mps2);
}

// A recipe's cross_axis_tol_pct overrides the datasheet's per model.
TEST(CrossAxis, RecipeOverridesTheTolerancePerModel) {
  auto recipe = two_dut_recipe();
  recipe.spec.mpu9250.cross_axis_tol_pct = 4.0;
  auto mpu = sim_dev(recipe.devices[0]);
  auto lsm = sim_dev(recipe.devices[1]);
  mpu.cross_axis_pct = {3, 0, 0, 0, 0, 0};
  lsm.cross_axis_pct = {3, 0, 0, 0, 0, 0};
  const auto run = e2e::screen(recipe, rig_with(mpu, lsm), "xaxis-override");
  EXPECT_TRUE(check(run.report.devices[0], "cross_axis_xy").passed);
  EXPECT_EQ((*check(run.report.devices[0], "cross_axis_xy").range)[1], 4.0);
  EXPECT_FALSE(check(run.report.devices[1], "cross_axis_xy").passed);  // LSM9DS1 keeps ±2 %
}

// Monte Carlo over 50 seeds of the simulated world (noise, stop angles as the rig lands them): the
// true non-orthogonality lies within 2u of the fitted one for ≥ 85 % of the fits. The y–z terms are
// 0 here: the unobservable y–z non-orthogonality K_yz shifts the fitted x–y term by ≈ K_yz·K_xz (and
// x–z by K_yz·K_xy), second order but with u ≈ 0.005 % comparable to the statistics (0.4 % and
// 1.8 % give 0.007 %, and the coverage drops to ≈ 85 %): what u covers is the noise, not that.
TEST(CrossAxis, TwoUCoverageOverFiftySeeds) {
  auto recipe = two_dut_recipe();
  int inside = 0, total = 0;
  for (uint64_t seed = 1; seed <= 50; ++seed) {
    auto mpu = sim_dev(recipe.devices[0]);
    auto lsm = sim_dev(recipe.devices[1]);
    const double a = 1.8 * std::sin(1.7 * double(seed)), b = 1.8 * std::cos(2.3 * double(seed));
    mpu.cross_axis_pct = {a, b, -b / 2, 0, a / 3, 0};
    lsm.cross_axis_pct = {b, -a, a / 2, 0, -b / 3, 0};
    const auto run = e2e::screen(recipe, rig_with(mpu, lsm, seed), "xaxis-mc");
    for (const auto& d : run.report.devices) {
      const auto& sd = d.spec.model == config::ChipModel::mpu9250 ? mpu : lsm;
      ASSERT_TRUE(d.calibration && d.calibration->fit.fitted);
      for (int k = 0; k < 2; ++k) {
        ++total;
        const auto& f = d.calibration->fit;
        inside += std::abs(f.cross_axis[k] - true_cosine(sd, 0, k + 1)) <= 2 * f.cross_axis_u[k];
      }
    }
    std::filesystem::remove_all(run.dir);
  }
  EXPECT_GE(inside, 0.85 * total) << inside << " of " << total;
  RecordProperty("coverage_2u", std::to_string(inside) + "/" + std::to_string(total));
  std::printf("cross-axis 2u coverage: %d of %d\n", inside, total);
}
