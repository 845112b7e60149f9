// The default end-of-line screening: 8 DUTs on the built-in simulated rig, as `tumblerig run`
// does without --rig. Also: analyze of its capture reproduces the run's figures.
#include <gtest/gtest.h>

#include "e2e_support.hpp"
#include "sim/sim_rig.hpp"

using namespace tr;

class DefaultScreening : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    recipe_ = new config::Recipe(config::load_recipe(e2e::fixture("recipes/eol_8dut.json")));
    run_ = new e2e::Run(e2e::screen(*recipe_, config::default_sim_rig(), "default"));
  }
  static void TearDownTestSuite() {
    delete run_;
    delete recipe_;
  }
  static config::Recipe* recipe_;
  static e2e::Run* run_;
};
config::Recipe* DefaultScreening::recipe_ = nullptr;
e2e::Run* DefaultScreening::run_ = nullptr;

TEST_F(DefaultScreening, EightTypicalDutsPass) {
  ASSERT_EQ(run_->report.devices.size(), 8u);
  for (const auto& d : run_->report.devices) {
    EXPECT_EQ(d.outcome, sequencer::Outcome::pass) << d.spec.id << " " << d.error;
    // 2 paper checks per segment; per axis self-test, bias, sensitivity, noise density, stuck and
    // saturation; cross_axis_xy and cross_axis_xz.
    EXPECT_EQ(d.checks.size(), 4u + 3u + 11u + 6u);
    // Typical biases of tens of mg are clearly visible before correction; after eq. 3 what is
    // left is the scale and misalignment the offsets cannot remove (eq. 2 folds (s-1)·g into the
    // offset), well inside the limit.
    for (const auto& seg : d.analysis.segments) {
      EXPECT_GT(seg.g_norm.std, 0.01);
      EXPECT_LT(seg.g_norm_corrected.std, recipe_->limits.g_norm_corrected_std_max_mps2);
    }
  }
  EXPECT_EQ(run_->report.outcome, sequencer::Outcome::pass);
  EXPECT_EQ(run_->report.rig_kind, "sim");
}

TEST_F(DefaultScreening, SummaryCountsTheBatch) {
  const auto j = e2e::read_json(run_->dir / "report.json");
  EXPECT_EQ(j["summary"]["duts"], 8);
  EXPECT_EQ(j["summary"]["pass"], 8);
  EXPECT_DOUBLE_EQ(j["summary"]["yield"].get<double>(), 1.0);
  EXPECT_EQ(j["summary"]["models"]["mpu9250"]["duts"], 4);
  // Typical biases are drawn within ±30 mg: the batch spread is tenths of m/s², not zero.
  EXPECT_GT(j["summary"]["models"]["lsm9ds1"]["offsets_std_mps2"][0].get<double>(), 0.01);
}

TEST_F(DefaultScreening, CaptureHoldsEverySample) {
  EXPECT_EQ(e2e::count_lines(run_->dir / "capture.csv"), 1u + 8u * 48u * 500u);
}

// The report against report.schema.json: tests/config/check_schemas.py (python3-jsonschema).

TEST_F(DefaultScreening, SameSeedSameFigures) {
  const auto again = e2e::screen(*recipe_, config::default_sim_rig(), "default-again");
  for (size_t i = 0; i < 8; ++i)
    EXPECT_EQ(again.report.devices[i].analysis.offsets_mps2, run_->report.devices[i].analysis.offsets_mps2);
}

TEST_F(DefaultScreening, FullCalibrationRecoversTheSimulatedScaleAndBias) {
  const auto rig = config::default_sim_rig();
  for (unsigned i = 0; i < 8; ++i) {
    const auto& d = run_->report.devices[i];
    const auto truth = sim::typical_device(recipe_->devices[i], rig.sim.seed, i);
    ASSERT_TRUE(d.calibration.has_value()) << d.spec.id;
    const auto& c = *d.calibration;
    ASSERT_TRUE(c.fit.fitted) << d.spec.id;
    // The part warms through the run (sim die temperature; its tempcos move bias and scale): the
    // fit measures them at the sweep's mean die temperature, read by the driver at every stop.
    double t_sum = 0;
    int t_n = 0;
    for (const auto& seg : d.analysis.segments)
      for (const auto& st : seg.stops) {
        ASSERT_TRUE(st.temperature_c.has_value());
        t_sum += *st.temperature_c;
        ++t_n;
      }
    const double dt = t_sum / t_n - 25.0;
    EXPECT_GT(dt, 0.5);  // it did warm (ambient 25 °C, 4 °C warm-up with τ 180 s over ≈ 300 s)
    for (int k = 0; k < 3; ++k) {
      const double s = truth.scale_factor[k] * (1 + truth.scale_tempco_per_c[k] * dt);
      const double b = truth.bias_mps2[k] + truth.bias_tempco_mps2_per_c[k] * dt;
      EXPECT_NEAR(c.fit.scale_factor[k], s, 5e-4) << d.spec.id << " axis " << k;
      EXPECT_NEAR(c.fit.bias_mps2[k], b, 0.01) << d.spec.id << " axis " << k;
    }
    // What eq. 2 leaves (scale folded into offsets) the full model removes.
    for (int s = 0; s < 2; ++s)
      EXPECT_LT(c.segments[s].g_norm_calibrated.std, 0.5 * d.analysis.segments[s].g_norm_corrected.std);
  }
}
