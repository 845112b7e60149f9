// The parameter checks on the simulated rig with real values: a part at the edge of the datasheet's
// tolerance passes everything, a part over it fails the check named after its defect.
#include <gtest/gtest.h>
#include <spdlog/fmt/fmt.h>

#include <set>

#include "e2e_support.hpp"
#include "sequencer/record_json.hpp"

using namespace tr;

namespace {

constexpr double kMg = 9.80665e-3;

// The default screening's schedule with one MPU-9250 and one LSM9DS1.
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

config::RigConfig rig_with(const config::SimDeviceConfig& mpu, const config::SimDeviceConfig& lsm) {
  auto rig = config::default_sim_rig();
  rig.sim.devices_from_recipe = false;
  rig.sim.devices = {mpu, lsm};
  return rig;
}

using e2e::check;
using e2e::failed;
using e2e::messages;

}  // namespace

// Every corner sign pattern at 98 % of the datasheet tolerance, bias and scale together: PASS on
// every check, paper checks included (the fixtures' limits were derived so they do).
TEST(ParameterChecks, PartsAtTheEdgeOfTolerancePassEverything) {
  const auto recipe = two_dut_recipe();
  for (int corner = 0; corner < 4; ++corner) {
    const double sb = corner & 1 ? 1 : -1, ss = corner & 2 ? 1 : -1;
    auto mpu = sim_dev(recipe.devices[0]);
    auto lsm = sim_dev(recipe.devices[1]);
    mpu.bias_mps2 = {sb * 0.98 * 60 * kMg, -sb * 0.98 * 60 * kMg, sb * 0.98 * 80 * kMg};
    mpu.scale_factor = {1 + ss * 0.98 * 0.03, 1 - ss * 0.98 * 0.03, 1 + ss * 0.98 * 0.03};
    lsm.bias_mps2 = {-sb * 0.98 * 90 * kMg, sb * 0.98 * 90 * kMg, sb * 0.98 * 90 * kMg};
    lsm.scale_factor = {1 - ss * 0.98 * 0.03, 1 + ss * 0.98 * 0.03, 1 - ss * 0.98 * 0.03};
    const auto run = e2e::screen(recipe, rig_with(mpu, lsm), "edge" + std::to_string(corner));
    for (const auto& d : run.report.devices) {
      EXPECT_EQ(d.outcome, sequencer::Outcome::pass) << d.spec.id << " corner " << corner << "\n" << messages(d);
      EXPECT_TRUE(failed(d).empty());
      // 2 paper checks per segment, 3 self-test, 11 parameter and 6 defect checks (stuck_*, saturation_*)
      EXPECT_EQ(d.checks.size(), 2u * 2u + 3u + 11u + 6u);
      // The fit recovers what was simulated.
      EXPECT_NEAR(check(d, "bias_z").value, (d.spec.model == config::ChipModel::mpu9250 ? mpu : lsm).bias_mps2[2], 2e-3);
    }
  }
}

TEST(ParameterChecks, BiasOverToleranceFailsTheBiasCheckOfThatAxis) {
  const auto recipe = two_dut_recipe();
  for (double sign : {1.0, -1.0}) {
    auto mpu = sim_dev(recipe.devices[0]);
    auto lsm = sim_dev(recipe.devices[1]);
    mpu.bias_mps2 = {0, sign * 1.2 * 60 * kMg, 0};  // 1.2 × the MPU-9250's ±60 mg on Y
    lsm.bias_mps2 = {0, 0, sign * 1.2 * 90 * kMg};  // 1.2 × the LSM9DS1's ±90 mg on Z
    const auto run = e2e::screen(recipe, rig_with(mpu, lsm), sign > 0 ? "bias+" : "bias-");
    const auto& m = run.report.devices[0];
    const auto& l = run.report.devices[1];
    EXPECT_EQ(m.outcome, sequencer::Outcome::fail);
    EXPECT_EQ(l.outcome, sequencer::Outcome::fail);
    EXPECT_EQ(failed(m), std::set<std::string>{"bias_y"}) << messages(m);
    EXPECT_EQ(failed(l), std::set<std::string>{"bias_z"}) << messages(l);
    const auto& c = check(m, "bias_y");
    EXPECT_EQ(c.comparison, "in");
    ASSERT_TRUE(c.range);
    EXPECT_NEAR((*c.range)[1], 60 * kMg, 1e-12);
    EXPECT_NEAR(c.value, sign * 72 * kMg, 2e-3);
    EXPECT_NE(c.message.find(sign > 0 ? "(+72 mg), limit ±60 mg" : "(−72 mg), limit ±60 mg"), std::string::npos)
        << c.message;
    EXPECT_GT(c.u, 0);
    EXPECT_LT(c.u, 1e-3);
  }
}

// The audit's −1.0 m/s² part: the axis reads below 0.9 g at its +g stop, yet it lay along +g, so
// eq. 2 determines its offset, and the part fails bias_x by name.
TEST(ParameterChecks, MinusOneMpsBiasIsMeasuredAndFailsBiasX) {
  const auto recipe = two_dut_recipe();
  auto mpu = sim_dev(recipe.devices[0]);
  mpu.bias_mps2 = {-1.0, 0, 0};
  const auto run = e2e::screen(recipe, rig_with(mpu, sim_dev(recipe.devices[1])), "bias-1");
  const auto& m = run.report.devices[0];
  EXPECT_TRUE(m.analysis.offset_sources[0].determined);
  EXPECT_NEAR(m.analysis.offsets_mps2[0], -1.0, 5e-3);  // eq. 2, the paper's offset
  EXPECT_EQ(failed(m), std::set<std::string>{"bias_x"}) << messages(m);
  EXPECT_NE(check(m, "bias_x").message.find("bias_x = −1.00"), std::string::npos) << check(m, "bias_x").message;
  EXPECT_NE(check(m, "bias_x").message.find("(−102 mg), limit ±60 mg"), std::string::npos) << check(m, "bias_x").message;
}

TEST(ParameterChecks, SensitivityErrorOverToleranceFailsTheSensitivityCheck) {
  const auto recipe = two_dut_recipe();
  auto mpu = sim_dev(recipe.devices[0]);
  auto lsm = sim_dev(recipe.devices[1]);
  mpu.scale_factor = {1.04, 1, 1};
  lsm.scale_factor = {1, 0.96, 1};
  const auto run = e2e::screen(recipe, rig_with(mpu, lsm), "scale4");
  const auto& m = run.report.devices[0];
  const auto& l = run.report.devices[1];
  EXPECT_TRUE(failed(m).count("sensitivity_x")) << messages(m);
  EXPECT_TRUE(failed(l).count("sensitivity_y")) << messages(l);
  for (const auto* d : {&m, &l})
    for (const auto& name : failed(*d))  // nothing else in the parameters: the paper's spreads may see it too
      EXPECT_TRUE(name.rfind("sensitivity_", 0) == 0 || name.rfind("g_norm", 0) == 0) << name;
  EXPECT_NEAR(check(m, "sensitivity_x").value, 1.04, 5e-4);
  // 1.04 within the noise (u ≈ 3·10⁻⁵): "+3.99 %" or "+4.00 %" depending on the seed's noise
  EXPECT_NE(check(m, "sensitivity_x").message.find(fmt::format("(+{:.2f} %), limit ±3 %", (check(m, "sensitivity_x").value - 1) * 100)),
            std::string::npos)
      << check(m, "sensitivity_x").message;
}

TEST(ParameterChecks, FiveTimesTheNoiseFailsNoiseDensity) {
  const auto recipe = two_dut_recipe();
  auto mpu = sim_dev(recipe.devices[0]);
  auto lsm = sim_dev(recipe.devices[1]);
  mpu.noise_ug_per_rthz = 5 * 300;
  lsm.noise_ug_per_rthz = 5 * 200;
  const auto run = e2e::screen(recipe, rig_with(mpu, lsm), "noise5");
  for (const auto& d : run.report.devices) {
    EXPECT_EQ(d.outcome, sequencer::Outcome::fail);
    const std::set<std::string> want{"noise_density_x", "noise_density_y", "noise_density_z"};
    for (const auto& n : want) EXPECT_TRUE(failed(d).count(n)) << d.spec.id << " " << n << "\n" << messages(d);
    const double nominal = d.spec.model == config::ChipModel::mpu9250 ? 1500 : 1000;
    EXPECT_NEAR(check(d, "noise_density_z").value, nominal, 0.05 * nominal);
  }
  // And the datasheet's noise is measured as the datasheet's.
  const auto ok = e2e::screen(recipe, rig_with(sim_dev(recipe.devices[0]), sim_dev(recipe.devices[1])), "noise1");
  EXPECT_NEAR(check(ok.report.devices[0], "noise_density_x").value, 300, 15);
  EXPECT_NEAR(check(ok.report.devices[1], "noise_density_x").value, 200, 10);
}

// The ± pairs estimate is in the report next to the fit; a recipe can judge by it instead, and can
// screen tighter than the datasheet.
TEST(ParameterChecks, PairsMethodAndRecipeOverrides) {
  auto recipe = two_dut_recipe();
  auto mpu = sim_dev(recipe.devices[0]);
  mpu.bias_mps2 = {40 * kMg, 0, 0};  // in the datasheet's ±60 mg
  mpu.scale_factor = {1.01, 1, 1};
  const auto rig = rig_with(mpu, sim_dev(recipe.devices[1]));
  const auto fit = e2e::screen(recipe, rig, "pairs-fit");
  const auto& fm = fit.report.devices[0];
  EXPECT_EQ(fm.outcome, sequencer::Outcome::pass) << messages(fm);
  ASSERT_TRUE(fm.calibration);
  const auto& pair_x = fm.calibration->pairs[0];
  ASSERT_TRUE(pair_x.determined) << pair_x.reason;
  EXPECT_NEAR(pair_x.bias_mps2, 40 * kMg, 3e-3);
  EXPECT_NEAR(pair_x.scale_factor, 1.01, 5e-4);
  EXPECT_GT(pair_x.bias_u_mps2, 0);
  const auto j = sequencer::to_json(fit.report)["devices"][0]["calibration"];
  EXPECT_TRUE(j["pairs"][0]["determined"].get<bool>());
  EXPECT_TRUE(j["noise"]["determined"].get<bool>());
  EXPECT_TRUE(sequencer::to_json(fit.report)["devices"][0]["checks"].back()["segment"].is_null());

  recipe.spec.method = config::ParameterMethod::pairs;
  recipe.spec.mpu9250.bias_tol_mg = std::array<double, 3>{30, 60, 80};
  const auto tight = e2e::screen(recipe, rig, "pairs-tight");
  const auto& tm = tight.report.devices[0];
  EXPECT_EQ(failed(tm), std::set<std::string>{"bias_x"}) << messages(tm);
  EXPECT_NEAR(check(tm, "bias_x").value, pair_x.bias_mps2, 1e-9);  // judged by the pairs
  EXPECT_NE(check(tm, "bias_x").message.find("limit ±30 mg (pairs)"), std::string::npos) << check(tm, "bias_x").message;
}

// With spec.self_test (the default) the chips' own self-test runs before the sweep and is judged per axis against
// the driver's window (MPU-9250: 0.5..1.5 × the factory trim; LSM9DS1: 70..1500 mg).
TEST(ParameterChecks, SelfTestIsJudgedPerAxisWhenTheRecipeAsks) {
  auto recipe = two_dut_recipe();
  const auto rig = rig_with(sim_dev(recipe.devices[0]), sim_dev(recipe.devices[1]));
  ASSERT_TRUE(recipe.spec.self_test);  // the default: part of every screening
  recipe.spec.self_test = false;
  EXPECT_FALSE(e2e::screen(recipe, rig, "st-off").report.devices[0].self_test);
  recipe.spec.self_test = true;
  const auto run = e2e::screen(recipe, rig, "st-on");
  for (const auto& d : run.report.devices) {
    ASSERT_TRUE(d.self_test) << d.spec.id;
    EXPECT_TRUE(d.self_test->supported);
    EXPECT_EQ(d.outcome, sequencer::Outcome::pass) << messages(d);
    for (const char* name : {"self_test_x", "self_test_y", "self_test_z"}) {
      const auto& c = check(d, name);
      EXPECT_TRUE(c.passed) << c.message;
      ASSERT_TRUE(c.range);
      EXPECT_GT(c.value, (*c.range)[0]);
      EXPECT_LT(c.value, (*c.range)[1]);
    }
    if (d.spec.model == config::ChipModel::lsm9ds1) {
      EXPECT_NEAR((*check(d, "self_test_x").range)[0], 70 * kMg, 1e-9);
      EXPECT_NEAR((*check(d, "self_test_x").range)[1], 1500 * kMg, 1e-9);
    }
  }
  const auto j = sequencer::to_json(run.report)["devices"][0];
  EXPECT_TRUE(j["self_test"]["passed"].get<bool>());
}
