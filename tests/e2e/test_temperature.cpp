// Temperature on the simulated rig: the chips' dies warm up, the drivers read TEMP_OUT / OUT_TEMP at
// every stop, tempcos move bias and scale as the die warms, and temperature_drift judges the change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
#include "e2e_support.hpp"
#include "sim/error_model.hpp"

using namespace tr;

namespace {

config::Recipe eol() { return config::load_recipe(e2e::fixture("recipes/eol_8dut.json")); }

std::vector<double> temperatures(const sequencer::DeviceRecord& d) {
  std::vector<double> t;
  for (const auto& seg : d.analysis.segments)
    for (const auto& st : seg.stops) t.push_back(st.temperature_c.value_or(NAN));
  return t;
}

const sequencer::Check* find(const sequencer::DeviceRecord& d, const std::string& n) {
  for (const auto& c : d.checks)
    if (c.name == n) return &c;
  return nullptr;
}

}  // namespace

TEST(Temperature, DriversReadTheWarmingDieAtEveryStop) {
  auto rig = config::default_sim_rig();
  rig.sim.ambient_c = 20;
  rig.sim.die_warmup_c = 6;
  rig.sim.die_warmup_tau_s = 120;
  const auto run = e2e::screen(eol(), rig, "temperature-warmup");
  ASSERT_EQ(run.report.outcome, sequencer::Outcome::pass) << run.report.error;
  const sim::DieThermal die{20, 6, 120};
  for (const auto& d : run.report.devices) {
    const auto t = temperatures(d);
    ASSERT_EQ(t.size(), 48u);
    // Rising through the run (the LSM9DS1's 1/16 °C steps can repeat), from near ambient towards 26 °C.
    for (size_t i = 1; i < t.size(); ++i) EXPECT_GE(t[i], t[i - 1] - 1e-9) << d.spec.id << " stop " << i;
    EXPECT_GT(t.front(), 20.0);
    EXPECT_LT(t.front(), 22.5);
    EXPECT_GT(t.back(), 24.5);
    EXPECT_LT(t.back(), 26.0);
    // Each reading is the die temperature within the sensor's resolution at some instant of the
    // run: the warm-up curve's range bounds it (register encoding checked both ways).
    const double lsb = d.spec.model == config::ChipModel::mpu9250 ? 1 / 333.87 : 1 / 16.0;
    EXPECT_LE(t.back(), die.at(hal::from_seconds(run.report.rig_s)) + lsb);
  }
  // The report carries them per stop.
  const auto j = e2e::read_json(run.dir / "report.json");
  EXPECT_NEAR(j["devices"][0]["segments"][0]["stops"][0]["temperature_c"].get<double>(), temperatures(run.report.devices[0])[0],
              1e-12);
}

TEST(Temperature, TempcosMoveTheFittedBiasWithinTheRunsTemperatureSpan) {
  const auto recipe = eol();
  auto rig = config::default_sim_rig();
  rig.sim.devices_from_recipe = false;
  rig.sim.die_warmup_c = 10;
  rig.sim.die_warmup_tau_s = 100;
  for (const auto& dev : recipe.devices) {
    config::SimDeviceConfig d;
    d.bus = dev.bus;
    d.address = dev.address;
    d.model = dev.model;
    d.bias_mps2 = {0.1, -0.1, 0.2};
    d.bias_tempco_mps2_per_c = {0.0147, 0, -0.0147};  // the MPU-9250 datasheet's ±1.5 mg/°C
    rig.sim.devices.push_back(d);
  }
  const auto run = e2e::screen(recipe, rig, "temperature-tempco");
  for (const auto& d : run.report.devices) {
    const auto t = temperatures(d);
    double mean = 0;
    for (double x : t) mean += x / double(t.size());
    ASSERT_TRUE(d.calibration && d.calibration->fit.fitted) << d.spec.id;
    const auto& b = d.calibration->fit.bias_mps2;
    // A warming part offers no single bias: the fit lands between its bias at the coolest and the
    // warmest stop (each axis weighs the stops differently: z is swept only in the later Y
    // segment), ≈ 0.1 m/s² from the 25 °C figure on x and z here; y is untouched. This ambiguity is
    // what temperature_drift bounds.
    const double t_lo = *std::min_element(t.begin(), t.end()), t_hi = *std::max_element(t.begin(), t.end());
    EXPECT_GT(mean - 25, 6);
    EXPECT_GE(b[0], 0.1 + 0.0147 * (t_lo - 25) - 0.005) << d.spec.id;
    EXPECT_LE(b[0], 0.1 + 0.0147 * (t_hi - 25) + 0.005) << d.spec.id;
    EXPECT_GT(b[0] - 0.1, 0.05) << d.spec.id;
    EXPECT_NEAR(b[1], -0.1, 0.01) << d.spec.id;
    EXPECT_LE(b[2], 0.2 - 0.0147 * (t_lo - 25) + 0.005) << d.spec.id;
    EXPECT_GE(b[2], 0.2 - 0.0147 * (t_hi - 25) - 0.005) << d.spec.id;
    EXPECT_LT(b[2] - 0.2, -0.05) << d.spec.id;
  }
}

TEST(Temperature, DriftBeyondTheRecipeLimitFails) {
  auto recipe = eol();
  recipe.limits.temperature_drift_max_c = 2.0;  // the default rig's dies warm ≈ 2.7 °C over the sweep
  const auto run = e2e::screen(recipe, config::default_sim_rig(), "temperature-drift");
  for (const auto& d : run.report.devices) {
    const auto* c = find(d, "temperature_drift");
    ASSERT_NE(c, nullptr) << d.spec.id;
    const auto t = temperatures(d);
    EXPECT_NEAR(c->value, *std::max_element(t.begin(), t.end()) - *std::min_element(t.begin(), t.end()), 1e-12);
    EXPECT_GT(c->value, 2.0);
    EXPECT_FALSE(c->passed);
    EXPECT_EQ(c->units, "degC");
    EXPECT_NE(c->message.find("limit 2 °C"), std::string::npos) << c->message;
    EXPECT_EQ(d.outcome, sequencer::Outcome::fail);
  }
  recipe.limits.temperature_drift_max_c = 5.0;
  const auto ok = e2e::screen(recipe, config::default_sim_rig(), "temperature-drift-ok");
  EXPECT_EQ(ok.report.outcome, sequencer::Outcome::pass) << ok.report.error;
  // Without the limit there is no such check (the recipe did not ask).
  const auto none = e2e::screen(eol(), config::default_sim_rig(), "temperature-none");
  EXPECT_EQ(find(none.report.devices[0], "temperature_drift"), nullptr);
}
