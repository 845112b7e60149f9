// The stillness gate on the simulated rig: capture waits until the fixture reads still, as long as
// the table's ringing takes; a table that never settles is a rig fault with the motor disabled.
#include <gtest/gtest.h>

#include <algorithm>

#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
#include "e2e_support.hpp"
#include "sequencer/stillness.hpp"

using namespace tr;

namespace {

config::Recipe eol() { return config::load_recipe(e2e::fixture("recipes/eol_8dut.json")); }

std::vector<double> settles(const sequencer::RunRecord& r) {
  std::vector<double> v;
  for (const auto& seg : r.devices.front().analysis.segments)
    for (const auto& st : seg.stops) v.push_back(st.settle_s.value_or(-1));
  return v;
}

}  // namespace

TEST(Stillness, ReadsStillOnNoiseButNotOnMotionOrExcessNoise) {
  const double sigma = 300 * 9.80665e-6 * std::sqrt(1.5707963 * 41);  // MPU-9250 datasheet noise at 41 Hz
  const auto m = sequencer::first_order_noise(Eigen::Vector3d::Constant(sigma), 41, 100, 0.0006);
  EXPECT_NEAR(m.rho1, std::exp(-2 * 3.14159265 * 0.41), 1e-6);
  auto first_stop = m;
  first_stop.rest_std_mps2.setZero();
  // Deterministic "noise" of the model's size: alternating ±σ keeps mean 0 and std ≈ σ.
  auto window = [&](double offset, double slope, double scale) {
    std::vector<Eigen::Vector3d> w;
    for (int i = 0; i < 10; ++i) {
      const double n = (i % 2 ? 1 : -1) * sigma * scale;
      w.push_back(Eigen::Vector3d(offset + slope * i + n, 9.81 + n, -n));
    }
    return w;
  };
  EXPECT_TRUE(sequencer::reads_still(window(0.1, 0, 1), window(0.1, 0, 1), m));
  // The mean moved by 0.2 m/s² between windows (a table still turning): far beyond 4·s·√(2/n_eff).
  EXPECT_FALSE(sequencer::reads_still(window(0.1, 0, 1), window(0.3, 0, 1), m));
  // Five times the noise at rest (a swinging table): not still; with no rest std yet (the first
  // stop) the steady means alone decide.
  EXPECT_FALSE(sequencer::reads_still(window(0.1, 0, 5), window(0.1, 0, 5), m));
  EXPECT_TRUE(sequencer::reads_still(window(0.1, 0, 5), window(0.1, 0, 5), first_stop));
  EXPECT_FALSE(sequencer::reads_still(window(0.1, 0, 1), window(0.3, 0, 1), first_stop));
}

TEST(Stillness, DefaultScreeningWaitsOnlyTheGateWindows) {
  auto recipe = eol();
  const auto run = e2e::screen(recipe, config::default_sim_rig(), "still-default");
  ASSERT_EQ(run.report.outcome, sequencer::Outcome::pass) << run.report.error;
  for (double s : settles(run.report)) EXPECT_NEAR(s, 0.2, 1e-6);  // two 0.1 s windows, still at once
}

TEST(Stillness, RingingTableIsWaitedOut) {
  auto recipe = eol();
  auto rig = config::default_sim_rig();
  rig.sim.ringing_deg = 3;  // a springy fixture: 3° of oscillation decaying with 0.4 s
  rig.sim.ringing_tau_s = 0.4;
  const auto gated = e2e::screen(recipe, rig, "still-ringing");
  ASSERT_EQ(gated.report.outcome, sequencer::Outcome::pass) << gated.report.error;
  const auto s = settles(gated.report);
  const double longest = *std::max_element(s.begin(), s.end());
  EXPECT_GT(longest, 0.6);   // the gate waited well beyond its two windows
  EXPECT_LT(longest, 4.0);   // but not to its timeout
  // Without the gate the same rig captures while the table still swings: the swing lands in the
  // stop's sample spread, which is what noise_density is measured from, and in the table angle.
  recipe.capture.still_window_s = 0;
  const auto blind = e2e::screen(recipe, rig, "still-blind");
  auto worst_noise = [](const sequencer::RunRecord& r) {
    double w = 0;
    for (const auto& d : r.devices) w = std::max(w, d.calibration->noise.density_ug_rthz.maxCoeff());
    return w;
  };
  std::printf("noise density: gated %.1f, blind %.1f ug/rtHz; rig check: gated %.3f, blind %.3f deg\n",
              worst_noise(gated.report), worst_noise(blind.report), gated.report.rig_check->max_abs_error_deg,
              blind.report.rig_check->max_abs_error_deg);
  EXPECT_GT(worst_noise(blind.report), 1.8 * worst_noise(gated.report));  // measured 2.3x: a false noise FAIL
}

TEST(Stillness, ATableThatNeverSettlesIsARigFault) {
  auto recipe = eol();
  recipe.capture.still_timeout_s = 2;
  auto rig = config::default_sim_rig();
  rig.sim.ringing_deg = 3;
  rig.sim.ringing_tau_s = 10;  // rings for the whole run
  const auto run = e2e::screen(recipe, rig, "still-never");
  EXPECT_EQ(run.report.outcome, sequencer::Outcome::error);
  EXPECT_NE(run.report.error.find("did not read still within 2 s"), std::string::npos) << run.report.error;
  ASSERT_TRUE(run.report.motion);
  EXPECT_FALSE(run.report.motion->table.enabled_at_end);
}
