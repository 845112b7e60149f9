// --write-offsets on the simulated rig: the registers get the fitted bias, and the antipodal
// re-capture measures the bias left, for parts whose scale is off by up to ±3 %.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "e2e_support.hpp"
#include "sequencer/offset_registers.hpp"
#include "sim/sim_rig.hpp"

using namespace tr;

namespace {

config::Recipe eol_recipe() { return config::load_recipe(e2e::fixture("recipes/eol_8dut.json")); }

// Four MPU-9250 (and four LSM9DS1) with biases within the datasheet's zero-g tolerance and every
// axis's scale ±3 % off (alternating sign, so every part has +3 % and −3 % axes).
config::RigConfig scaled_parts(const config::Recipe& recipe, uint64_t seed) {
  config::RigConfig rig = config::default_sim_rig();
  rig.sim.seed = seed;
  rig.sim.devices_from_recipe = false;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (unsigned i = 0; i < recipe.devices.size(); ++i) {
    auto d = sim::typical_device(recipe.devices[i], seed, i);
    for (int k = 0; k < 3; ++k) {
      d.bias_mps2[k] = 0.6 * u(rng);  // ≈ ±60 mg
      d.scale_factor[k] = 1.0 + ((i + k + seed) % 2 ? 0.03 : -0.03);
      // No tempco: this is the register step's arithmetic against scale errors. A part that warms
      // moves its bias by tempco·ΔT between the sweep (whose mean temperature the fit's bias
      // belongs to) and the verification; that is the temperature_drift check's business.
      d.bias_tempco_mps2_per_c[k] = 0;
      d.scale_tempco_per_c[k] = 0;
    }
    rig.sim.devices.push_back(d);
  }
  return rig;
}

}  // namespace

TEST(OffsetRegisters, FittedBiasLeavesAResidualWithinTwoUPlusOneLsbOnThreePercentScaleParts) {
  const auto recipe = eol_recipe();
  const double lsb = sequencer::offset_register_lsb_mps2();
  int parts = 0;
  double worst_measured = 0, worst_true = 0, worst_ratio = 0;
  for (uint64_t seed : {3u, 11u, 29u, 47u, 83u}) {
    const auto rig = scaled_parts(recipe, seed);
    sequencer::RunOptions opt;
    opt.write_offset_registers = true;
    const auto run = e2e::screen(recipe, rig, "offsets-" + std::to_string(seed), opt);
    for (size_t i = 0; i < run.report.devices.size(); ++i) {
      const auto& d = run.report.devices[i];
      ASSERT_TRUE(d.offset_registers.has_value()) << d.spec.id;
      const auto& o = *d.offset_registers;
      if (d.spec.model != config::ChipModel::mpu9250) {
        EXPECT_FALSE(o.written);
        continue;
      }
      ASSERT_TRUE(o.written) << d.spec.id << ": " << o.error << o.reason;
      ASSERT_TRUE(o.verify_bias.has_value());
      const auto& v = *o.verify_bias;
      const auto& sim_dev = rig.sim.devices[i];
      ++parts;
      for (int k = 0; k < 3; ++k) {
        // The interface: written_mps2 is the programmed correction, whole LSBs, next to the fitted bias.
        EXPECT_NEAR(o.written_mps2[k] / lsb, std::round(o.written_mps2[k] / lsb), 1e-9);
        EXPECT_LE(std::abs(o.written_mps2[k] - o.bias_mps2[k]), 0.5 * lsb + 1e-12);
        EXPECT_DOUBLE_EQ(o.bias_mps2[k], d.calibration->fit.bias_mps2[k]);
        // Measured residual bias within 2u + one LSB...
        const double tol = 2 * v.residual_bias_u_mps2[k] + lsb;
        EXPECT_DOUBLE_EQ(v.tolerance_mps2[k], tol);
        EXPECT_LE(std::abs(v.residual_bias_mps2[k]), tol) << d.spec.id << " seed " << seed << " axis " << k;
        // ...and so is the truth the sim knows: the bias the part was given minus the correction.
        const double truth = sim_dev.bias_mps2[k] - o.written_mps2[k];
        EXPECT_LE(std::abs(truth), tol) << d.spec.id << " seed " << seed << " axis " << k;
        // The measurement sees the truth.
        EXPECT_NEAR(v.residual_bias_mps2[k], truth, 4 * v.residual_bias_u_mps2[k] + 1e-4);
        worst_measured = std::max(worst_measured, std::abs(v.residual_bias_mps2[k]));
        worst_true = std::max(worst_true, std::abs(truth));
        worst_ratio = std::max(worst_ratio, std::abs(v.residual_bias_mps2[k]) / tol);
      }
      EXPECT_TRUE(v.passed);
      EXPECT_TRUE(o.verify->passed);
      EXPECT_EQ(v.positions.size(), 4u);
    }
  }
  std::printf("offset registers, %d MPU-9250 parts with +/-3 %% scale: worst |residual bias| measured %.4f m/s^2, true %.4f "
              "m/s^2, worst measured/(2u+LSB) %.2f (LSB %.4f m/s^2)\n",
              parts, worst_measured, worst_true, worst_ratio, lsb);
  EXPECT_EQ(parts, 20);
}

// What the old step did, writing the eq. 2 offsets (b + (s−1)·g): the antipodal verification sees
// the scale in the bias and fails the part, where the same-stop re-capture could not.
TEST(OffsetRegisters, AScaleContaminatedBiasIsSeenByTheAntipodalVerification) {
  const auto recipe = config::load_recipe(e2e::fixture("recipes/paper_procedure.json"));
  auto rig = config::load_rig_config(e2e::fixture("rigs/paper_sim.json"));
  rig.sim.devices[0].scale_factor = {1.01, 1.0, 0.99};  // the MPU-9250
  config::check_rig_against_recipe(rig, recipe);
  auto dir = e2e::fresh_dir("offsets-eq2");
  auto st = station::build_station(rig, recipe);
  sequencer::RunOptions opt;
  opt.out_dir = dir.string();
  opt.progress = false;
  auto rep = sequencer::run_screening(recipe, st, opt);
  auto& mpu = rep.devices[0];
  ASSERT_EQ(mpu.spec.model, config::ChipModel::mpu9250);
  ASSERT_TRUE(mpu.calibration && mpu.calibration->fit.fitted);
  mpu.calibration->fit.bias_mps2 = mpu.analysis.offsets_mps2;  // pretend the fit said what eq. 2 says
  sequencer::write_and_verify_offsets({{&mpu, st.duts[0].driver.get()}}, *st.clock, *st.table, recipe.segments.back().axis,
                                      recipe);
  st.disable_motors();
  ASSERT_TRUE(mpu.offset_registers && mpu.offset_registers->written);
  const auto& o = *mpu.offset_registers;
  EXPECT_TRUE(o.verify->passed);  // the same stop cannot see it
  ASSERT_TRUE(o.verify_bias.has_value());
  EXPECT_FALSE(o.verify_bias->passed);
  // x: s = 1.01 → left reading ≈ −0.098 m/s² at 0 g; z: s = 0.99 → ≈ +0.098.
  EXPECT_NEAR(o.verify_bias->residual_bias_mps2[0], -0.01 * 9.8123, 0.01);
  EXPECT_NEAR(o.verify_bias->residual_bias_mps2[2], +0.01 * 9.8123, 0.01);
  EXPECT_EQ(mpu.outcome, sequencer::Outcome::fail);
}

// A table whose soft limit keeps it from the verification positions gets no unverifiable write.
TEST(OffsetRegisters, NothingIsWrittenWhenTheTableCannotReachTheVerificationPositions) {
  auto recipe = config::load_recipe(e2e::fixture("recipes/paper_procedure.json"));
  for (auto& seg : recipe.segments) seg.angles_deg = {0, 20, 40, 60, 80, 100, 120, 140};
  recipe.offset_stops = {};
  auto rig = config::load_rig_config(e2e::fixture("rigs/paper_sim.json"));
  rig.table.max_travel_deg = 160;
  sequencer::RunOptions opt;
  opt.write_offset_registers = true;
  const auto run = e2e::screen(recipe, rig, "offsets-reach", opt);
  const auto& mpu = run.report.devices[0];
  ASSERT_TRUE(mpu.calibration && mpu.calibration->fit.fitted) << mpu.calibration->fit.reason;
  ASSERT_TRUE(mpu.offset_registers.has_value());
  EXPECT_FALSE(mpu.offset_registers->written);
  EXPECT_NE(mpu.offset_registers->error.find("out of the table's reach"), std::string::npos) << mpu.offset_registers->error;
  EXPECT_EQ(run.report.outcome, sequencer::Outcome::error);
}
