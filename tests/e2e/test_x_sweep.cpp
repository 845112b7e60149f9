// The third sweep (issue 9): "axis": "X" puts gravity in the y–z plane, which makes the y–z
// non-orthogonality observable and the nine-parameter model allowed; "auto" lets the data choose.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "e2e_support.hpp"
#include "sequencer/record_json.hpp"

using namespace tr;

namespace {

config::Recipe two_dut_xyz() {
  auto r = config::load_recipe(e2e::fixture("recipes/eol_xyz.json"));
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

// diag(s)·(I + C) of the sim (the misalignment rotation changes no cosine and no row length).
Eigen::Matrix3d sensing(const config::SimDeviceConfig& d) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  const auto& c = d.cross_axis_pct;
  a(0, 1) = c[0] / 100, a(0, 2) = c[1] / 100, a(1, 0) = c[2] / 100;
  a(1, 2) = c[3] / 100, a(2, 0) = c[4] / 100, a(2, 1) = c[5] / 100;
  return Eigen::Vector3d(d.scale_factor[0], d.scale_factor[1], d.scale_factor[2]).asDiagonal() * a;
}
double true_cosine(const config::SimDeviceConfig& d, int i, int j) {
  const Eigen::Matrix3d a = sensing(d);
  return a.row(i).dot(a.row(j)) / (a.row(i).norm() * a.row(j).norm());
}

using e2e::check;
using e2e::messages;

}  // namespace

// ±2 % on all six C_ij (y–z non-orthogonality C_yz + C_zy up to 4 %), Z, Y and X sweeps, the
// nine-parameter model: cross_axis_yz is judged and recovers the y–z cosine within 2u.
TEST(XSweep, NineParameterFitRecoversTheYZTerm) {
  auto recipe = two_dut_xyz();
  recipe.calibration.model = config::CalibrationModel::bias_scale_cross_yz;
  auto mpu = sim_dev(recipe.devices[0]);
  auto lsm = sim_dev(recipe.devices[1]);
  // Each C_ij up to 2 %, each non-orthogonality C_ij + C_ji within the ±2 % tolerance.
  mpu.cross_axis_pct = {2, -2, -1, 1.5, 1, 0.4};  // xy 1 %, xz −1 %, yz 1.9 %
  mpu.bias_mps2 = {0.2, -0.3, 0.25};
  mpu.scale_factor = {1.01, 0.99, 1.005};
  lsm.cross_axis_pct = {-1, 2, 0.5, -2, -1, 1.2};  // xy −0.5 %, xz 1 %, yz −0.8 %
  const auto run = e2e::screen(recipe, rig_with(mpu, lsm), "xsweep-nine");
  ASSERT_TRUE(run.report.rig_check);
  EXPECT_TRUE(run.report.rig_check->passed) << run.report.rig_check->max_abs_error_deg;
  for (const auto& d : run.report.devices) {
    const auto& sd = d.spec.model == config::ChipModel::mpu9250 ? mpu : lsm;
    ASSERT_TRUE(d.calibration && d.calibration->fit.fitted) << d.calibration->fit.reason;
    EXPECT_EQ(d.outcome, sequencer::Outcome::pass) << d.spec.id << "\n" << messages(d);
    ASSERT_EQ(d.analysis.segments.size(), 3u);
    EXPECT_EQ(d.analysis.segments[2].axis, config::SweepAxis::X);
    const char* names[3] = {"cross_axis_xy", "cross_axis_xz", "cross_axis_yz"};
    const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    for (int k = 0; k < 3; ++k) {
      const auto& c = check(d, names[k]);
      // The y–z term, new with the X sweep, within 2u; the others (as before) within 3u.
      EXPECT_NEAR(c.value, 100 * true_cosine(sd, pairs[k][0], pairs[k][1]), (k == 2 ? 2 : 3) * c.u) << c.message;
      EXPECT_GT(c.u, 0);
    }
    // Scale is the sensing direction's length; bias the configured one.
    const Eigen::Matrix3d a = sensing(sd);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(d.calibration->fit.scale_factor[k], a.row(k).norm(), 3 * d.calibration->fit.scale_u[k] + 2e-5);
      EXPECT_NEAR(d.calibration->fit.bias_mps2[k], sd.bias_mps2[k], 3 * d.calibration->fit.bias_u_mps2[k] + 2e-4);
    }
    // 3 segments × 2 paper checks, self-test 3, 12 parameter checks (3 bias, 3 sensitivity, 3
    // cross, 3 noise), stuck_* and saturation_* 6.
    EXPECT_EQ(d.checks.size(), 3u * 2u + 3u + 12u + 6u);
  }
  const auto j = sequencer::to_json(run.report);
  const auto& cal = j["devices"][0]["calibration"];
  EXPECT_EQ(cal["model"], "bias+scale+cross+yz");
  EXPECT_NEAR(cal["cross_axis_pct"]["yz"].get<double>(), 1.9, 0.05);
  EXPECT_GT(cal["cross_axis_u_pct"]["yz"].get<double>(), 0.0);
  EXPECT_TRUE(cal["unobservable"].empty());
  EXPECT_EQ(cal["model_choice"]["requested"], "bias+scale+cross+yz");
  EXPECT_EQ(cal["model_choice"]["candidates"].size(), 3u);
  EXPECT_EQ(cal["segments"][2]["axis"], "X");
  // The operator was asked for the X remount, and capture.csv holds X rows.
  std::ifstream csv(run.dir / "capture.csv");
  std::string line;
  size_t x_rows = 0;
  while (std::getline(csv, line)) x_rows += line.find(",X,") != std::string::npos;
  EXPECT_EQ(x_rows, 2u * 24u * size_t(recipe.capture.samples));
}

// "auto" on parts without cross terms keeps the six-parameter model; with ±2 % terms it takes the
// largest model the schedule observes (eight with Z and Y, nine with X too).
TEST(XSweep, AutoChoosesTheModelTheDataSupport) {
  auto recipe = two_dut_xyz();
  ASSERT_EQ(recipe.calibration.model, config::CalibrationModel::automatic);  // the fixture's choice
  auto mpu = sim_dev(recipe.devices[0]);
  auto lsm = sim_dev(recipe.devices[1]);
  mpu.bias_mps2 = lsm.bias_mps2 = {0.1, -0.2, 0.15};
  {
    const auto run = e2e::screen(recipe, rig_with(mpu, lsm), "xsweep-auto-zero");
    for (const auto& d : run.report.devices) {
      ASSERT_TRUE(d.calibration && d.calibration->fit.fitted) << d.calibration->fit.reason;
      EXPECT_EQ(d.calibration->fit.model, config::CalibrationModel::bias_scale) << d.calibration->fit.choice.reason;
      EXPECT_EQ(d.outcome, sequencer::Outcome::pass) << messages(d);
      for (const auto& c : d.checks) EXPECT_EQ(c.name.find("cross_axis"), std::string::npos) << c.name;
      for (const auto& cand : d.calibration->fit.choice.candidates) {
        EXPECT_TRUE(cand.fitted);
        // An exact model and white-ish noise: the residual is what the stop means' u say.
        EXPECT_NEAR(cand.chi2_dof, 1.0, 0.6) << config::to_string(cand.model);
      }
    }
    const auto j = sequencer::to_json(run.report);
    EXPECT_EQ(j["devices"][0]["calibration"]["model"], "bias+scale");
    EXPECT_EQ(j["devices"][0]["calibration"]["model_choice"]["requested"], "auto");
  }
  mpu.cross_axis_pct = {2, -2, 2, -2, 2, 2};
  lsm.cross_axis_pct = {-2, 2, -2, 2, -2, -2};
  {
    const auto run = e2e::screen(recipe, rig_with(mpu, lsm), "xsweep-auto-cross");
    for (const auto& d : run.report.devices) {
      ASSERT_TRUE(d.calibration && d.calibration->fit.fitted);
      EXPECT_EQ(d.calibration->fit.model, config::CalibrationModel::bias_scale_cross_yz)
          << d.calibration->fit.choice.reason;
      EXPECT_NO_THROW(check(d, "cross_axis_yz"));
    }
  }
  auto zy = recipe;
  zy.segments.pop_back();  // Z and Y only: y–z unobservable, eight parameters at most
  const auto run = e2e::screen(zy, rig_with(mpu, lsm), "xsweep-auto-zy");
  for (const auto& d : run.report.devices) {
    ASSERT_TRUE(d.calibration && d.calibration->fit.fitted);
    EXPECT_EQ(d.calibration->fit.model, config::CalibrationModel::bias_scale_cross) << d.calibration->fit.choice.reason;
    EXPECT_EQ(d.calibration->fit.unobservable, (std::vector<std::string>{"cross_axis_yz"}));
    EXPECT_THROW(check(d, "cross_axis_yz"), std::exception);
  }
  const auto j = sequencer::to_json(run.report);
  EXPECT_EQ(j["devices"][0]["calibration"]["unobservable"], nlohmann::json::array({"cross_axis_yz"}));
}

// A flip axis turns the fixture about x: it cannot reach the X orientation, and the rig config
// says so before anything moves.
TEST(XSweep, FlipAxisRigRefusesAnXSegment) {
  const auto recipe = config::load_recipe(e2e::fixture("recipes/eol_xyz.json"));
  try {
    config::check_rig_against_recipe(config::load_rig_config(e2e::fixture("rigs/sim_flip.json")), recipe);
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/segments/2/axis"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("flip"), std::string::npos) << e.what();
  }
}

// The demo fixture end to end through the CLI: validate, run on the built-in rig, analyze its capture.
TEST(XSweep, EolXyzFixtureValidatesRunsAndAnalyzes) {
  const auto dir = e2e::fresh_dir("xsweep-cli");
  const std::string recipe = e2e::fixture("recipes/eol_xyz.json");
  const auto v = e2e::run_cli("validate " + e2e::q(recipe));
  EXPECT_EQ(v.code, 0) << v.out;
  EXPECT_NE(v.out.find("8 devices, 3 segments, 72 stops"), std::string::npos) << v.out;
  const auto r = e2e::run_cli("run --no-serials " + e2e::q(recipe) + " --out " + e2e::q((dir / "run").string()) + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("X: |g| std"), std::string::npos) << r.out;
  const auto j = e2e::read_json(dir / "run" / "report.json");
  ASSERT_EQ(j["devices"].size(), 8u);
  for (const auto& d : j["devices"]) {
    EXPECT_EQ(d["segments"].size(), 3u);
    EXPECT_EQ(d["segments"][2]["axis"], "X");
    EXPECT_EQ(d["calibration"]["model_choice"]["requested"], "auto");
    EXPECT_TRUE(d["calibration"]["unobservable"].empty());
  }
  const auto a = e2e::run_cli("analyze " + e2e::q((dir / "run" / "capture.csv").string()) + " --recipe " +
                              e2e::q(recipe) + " --out " + e2e::q((dir / "analyze").string()) + " -q");
  EXPECT_EQ(a.code, 0) << a.out;
  const auto ja = e2e::read_json(dir / "analyze" / "report.json");
  for (size_t i = 0; i < 8; ++i)
    EXPECT_EQ(ja["devices"][i]["calibration"]["model"], j["devices"][i]["calibration"]["model"]) << i;
}
