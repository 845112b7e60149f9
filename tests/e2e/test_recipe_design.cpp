// The recipe designer (station/recipe_design.hpp, `tumblerig design`) and the fast recipe it wrote
// (fixtures/recipes/eol_fast.json), against real screenings on the simulated rig.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "e2e_support.hpp"
#include "sim/sim_rig.hpp"
#include "station/recipe_design.hpp"

using namespace tr;

namespace {

config::Recipe paper() { return config::load_recipe(e2e::fixture("recipes/eol_8dut.json")); }
config::Recipe fast() { return config::load_recipe(e2e::fixture("recipes/eol_fast.json")); }

// The targets eol_fast.json was designed for (README, "A fast recipe").
station::DesignTargets fast_targets() {
  station::DesignTargets t;
  t.u_fraction = 0.004;
  return t;
}

}  // namespace

TEST(FastRecipe, KeepsThePaperStructureOnThePaperFixture) {
  const auto f = fast(), p = paper();
  config::check_rig_against_recipe(config::default_sim_rig(), f);
  ASSERT_EQ(f.devices.size(), p.devices.size());
  for (size_t i = 0; i < p.devices.size(); ++i) {
    EXPECT_EQ(f.devices[i].model, p.devices[i].model);
    EXPECT_EQ(f.devices[i].bus, p.devices[i].bus);
    EXPECT_EQ(f.devices[i].address, p.devices[i].address);
  }
  ASSERT_EQ(f.segments.size(), 2u);
  EXPECT_EQ(f.segments[0].axis, config::SweepAxis::Z);
  EXPECT_EQ(f.segments[1].axis, config::SweepAxis::Y);
  // Its own |g| limits (derived for its schedule), and the paper's gate and self-test.
  EXPECT_GT(f.limits.g_norm_std_max_mps2, 0);
  EXPECT_GT(f.limits.g_norm_corrected_std_max_mps2, 0);
  EXPECT_TRUE(f.spec.self_test);
  EXPECT_DOUBLE_EQ(f.capture.still_window_s, p.capture.still_window_s);
}

TEST(FastRecipe, IsWhatTheDesignerChooses) {
  const auto rig = config::default_sim_rig();
  const double fixed = station::measure_fixed_s(paper(), rig, e2e::fresh_dir("design-fixed").string());
  const auto d = station::design(paper(), rig, fixed, fast_targets());
  ASSERT_TRUE(d.meets_targets);
  const auto f = fast();
  EXPECT_EQ(d.choice.angles_deg, f.segments[0].angles_deg);
  EXPECT_EQ(d.choice.angles_deg, f.segments[1].angles_deg);
  EXPECT_EQ(d.choice.samples, f.capture.samples);
  EXPECT_DOUBLE_EQ(d.choice.rate_hz, f.capture.rate_hz);
  EXPECT_EQ(d.choice.bandwidth_hz, f.capture.bandwidth_hz);
  for (const auto& c : d.checks) EXPECT_LE(c.fraction, c.target) << c.model << " " << c.check;
  for (const auto& m : d.models) EXPECT_LE(m.nack_escape, fast_targets().nack_escape) << m.model;
}

TEST(FastRecipe, PassesEndToEndInAFifthOfThePaperRigTime) {
  const auto rig = config::default_sim_rig();
  const auto p = e2e::screen(paper(), rig, "design-paper");
  const auto f = e2e::screen(fast(), rig, "design-fast");
  EXPECT_EQ(p.report.outcome, sequencer::Outcome::pass);
  ASSERT_EQ(f.report.outcome, sequencer::Outcome::pass) << f.report.error;
  for (const auto& d : f.report.devices) EXPECT_EQ(d.outcome, sequencer::Outcome::pass) << e2e::messages(d);
  // Both measured the same way: the rig time of a whole run (probe, self-tests, homing, sweeps).
  EXPECT_GT(p.report.rig_s, 290);
  EXPECT_LE(f.report.rig_s, 0.2 * p.report.rig_s) << f.report.rig_s << " s against " << p.report.rig_s << " s";
}

TEST(RecipeDesign, PredictsRigTimeAndUncertaintiesOfARealRun) {
  const auto rig = config::default_sim_rig();
  const double fixed = station::measure_fixed_s(paper(), rig, e2e::fresh_dir("design-fixed2").string());
  for (const auto& recipe : {paper(), fast()}) {
    const auto pred = station::predict(recipe, rig, fixed, fast_targets());
    const auto run = e2e::screen(recipe, rig, "design-" + recipe.name);
    ASSERT_EQ(run.report.outcome, sequencer::Outcome::pass) << run.report.error;
    EXPECT_NEAR(pred.time.total_s, run.report.rig_s, 0.01 * run.report.rig_s) << recipe.name;
    // u of the parameter checks: the reported u of every DUT against the prediction for its model.
    // The paper's five-minute run lets the default parts' temperature drift show in the fit's
    // residuals, which the fit then charges to its u (Birge ratio): only the fast recipe is held to
    // the noise-only prediction; the paper's reported u may only be larger.
    std::map<std::pair<std::string, std::string>, double> want;
    for (const auto& c : pred.checks) want[{c.model, c.check}] = c.u;
    int compared = 0;
    for (const auto& d : run.report.devices)
      for (const auto& c : d.checks) {
        const auto it = want.find({config::to_string(d.spec.model), c.name});
        if (it == want.end() || c.name.rfind("noise_density_", 0) == 0) continue;
        ++compared;
        if (recipe.name == "eol_fast")
          EXPECT_NEAR(c.u, it->second, 0.10 * it->second) << d.spec.id << " " << c.name;
        else
          EXPECT_GT(c.u, 0.9 * it->second) << d.spec.id << " " << c.name;
      }
    EXPECT_EQ(compared, 8 * 8) << recipe.name;  // 8 DUTs × (3 bias, 3 sensitivity, 2 cross-axis)
  }
}

TEST(RecipeDesign, NoiseDensityUncertaintyIsPredictedOnAverage) {
  // A run's u(noise_density) is the spread of its per-stop figures over √stops: itself a noisy
  // estimate from 10 stops, so the prediction is checked on the mean over the fixture's 24 axes.
  const auto rig = config::default_sim_rig();
  const auto f = fast();
  const auto pred = station::predict(f, rig, 0, fast_targets());
  const auto run = e2e::screen(f, rig, "design-noise");
  double ratio = 0;
  int n = 0;
  for (const auto& d : run.report.devices)
    for (const auto& c : d.checks)
      for (const auto& p : pred.checks)
        if (p.check == c.name && p.model == config::to_string(d.spec.model) && c.name.rfind("noise_density_", 0) == 0) {
          ratio += c.u / p.u;
          ++n;
        }
  ASSERT_EQ(n, 24);
  EXPECT_NEAR(ratio / n, 1.0, 0.25);
}

TEST(RecipeDesign, RefusesSchedulesThatCannotScreen) {
  // Four axis-aligned stops cannot see the non-orthogonality, and 60° steps put no stop near +y:
  // neither may come out of the designer, however long it captures.
  auto r = paper();
  r.segments = {{config::SweepAxis::Z, {0, 90, 180, 270}}, {config::SweepAxis::Y, {0, 90, 180, 270}}};
  EXPECT_FALSE(station::predict(r, config::default_sim_rig(), 0, fast_targets()).meets_targets);
  r.segments = {{config::SweepAxis::Z, {0, 60, 120, 180, 240, 300}}, {config::SweepAxis::Y, {0, 60, 120, 180, 240, 300}}};
  r.capture.samples = 5000;
  EXPECT_FALSE(station::predict(r, config::default_sim_rig(), 0, fast_targets()).meets_targets);
}

TEST(RecipeDesign, PredictsTheBusTransfersTheNackScreenCountsOn) {
  // The transfers each DUT sees decide whether an intermittent NACK shows in a run; the prediction
  // counts the stops' and the stillness gate's FIFO reads only, so a real run's bus (probe, reset,
  // self-test, configuration, starting and stopping the FIFO at every capture, temperature reads)
  // carries somewhat more, never fewer: the prediction is a lower bound, on the safe side.
  const auto rig = config::default_sim_rig();
  for (const auto& recipe : {paper(), fast()}) {
    const auto pred = station::predict(recipe, rig, 0, fast_targets());
    std::map<std::string, double> per_model;
    for (const auto& m : pred.models) per_model[m.model] = m.transfers;
    sequencer::RunOptions opt;
    opt.out_dir = e2e::fresh_dir("design-bus-" + recipe.name).string();
    opt.progress = false;
    auto st = station::build_station(rig, recipe);
    const auto rec = sequencer::run_screening(recipe, st, opt);
    ASSERT_EQ(rec.outcome, sequencer::Outcome::pass) << rec.error;
    for (const std::string bus : {"i2c-1", "i2c-2"}) {
      double want = 0;
      for (const auto& d : recipe.devices)
        if (d.bus == bus) want += per_model.at(config::to_string(d.model));
      const double got = double(station::sim_world(st).bus(bus).transfers());
      EXPECT_GE(got, want) << recipe.name << " " << bus;
      EXPECT_LE(got, 1.25 * want) << recipe.name << " " << bus;
    }
  }
}
