// The simulated defects (rig config devices[].faults) and the checks named after them: a part with a
// stuck axis fails stuck_<axis>, one that clips fails saturation_<axis>, a weak or strong self-test
// fails self_test_<axis>, and an intermittent contact (NACKs) ends the DUT as ERROR, while the healthy
// parts on the same fixture pass.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "config/json_error.hpp"
#include "hal/i2c.hpp"
#include "e2e_support.hpp"
#include "sequencer/exit_codes.hpp"
#include "sequencer/record_json.hpp"

using namespace tr;
using nlohmann::json;

namespace {

constexpr double kMg = 9.80665e-3;

// The default screening's schedule (24 + 24 stops, 500 samples, 100 Hz) with one faulty and one
// healthy part of each model: dut1 (MPU-9250, i2c-1 0x68), dut2 (MPU-9250, 0x69), dut5 (LSM9DS1,
// 0x6a), dut6 (LSM9DS1, 0x6b), all on i2c-1.
config::Recipe four_dut_recipe() {
  auto r = config::load_recipe(e2e::fixture("recipes/eol_8dut.json"));
  r.devices = {r.devices[0], r.devices[1], r.devices[4], r.devices[5]};
  return r;
}

config::RigConfig rig_for(const config::Recipe& recipe) {
  auto rig = config::default_sim_rig();
  rig.sim.devices_from_recipe = false;
  for (const auto& d : recipe.devices) {
    config::SimDeviceConfig s;
    s.bus = d.bus;
    s.address = d.address;
    s.model = d.model;
    rig.sim.devices.push_back(s);
  }
  return rig;
}

const sequencer::DeviceRecord& by_id(const sequencer::RunRecord& r, const std::string& id) {
  for (const auto& d : r.devices)
    if (d.spec.id == id) return d;
  throw std::runtime_error("no device " + id);
}

using e2e::check;
using e2e::failed;
using e2e::messages;

// The healthy parts: PASS, every defect check clean, each axis following gravity at its sensitivity.
void expect_healthy(const sequencer::DeviceRecord& d) {
  EXPECT_EQ(d.outcome, sequencer::Outcome::pass) << d.spec.id << "\n" << messages(d);
  for (const char* ax : {"x", "y", "z"}) {
    const auto& st = check(d, std::string("stuck_") + ax);
    EXPECT_TRUE(st.passed) << st.message;
    EXPECT_NEAR(st.value, 1.0, 0.01) << st.message;  // typical parts: scale 1, no sensitivity error
    const auto& sat = check(d, std::string("saturation_") + ax);
    EXPECT_TRUE(sat.passed) << sat.message;
    EXPECT_EQ(sat.value, 0.0);
  }
}

}  // namespace

TEST(FaultKnobs, TheRigConfigReadsTheFaultsObject) {
  const auto rig = config::parse_rig_config(json::parse(R"({
    "kind": "sim",
    "devices": [{"bus": "i2c-1", "address": "0x68", "model": "mpu9250",
                 "faults": {"stuck": {"axis": "x", "value_mps2": 0.5}, "saturation": {"axis": "y", "level_mps2": 5.0},
                            "self_test_gain": 0.2, "nack_rate": 0.01}},
                {"bus": "i2c-1", "address": "0x69", "model": "mpu9250", "faults": {"stuck": {"axis": "z", "value_mps2": -1}}},
                {"bus": "i2c-1", "address": "0x6a", "model": "lsm9ds1"}]
  })"), "faults.json");
  const auto& f = rig.sim.devices[0].faults;
  ASSERT_TRUE(f.stuck);
  EXPECT_EQ(f.stuck->axis, 0);
  EXPECT_DOUBLE_EQ(f.stuck->value_mps2, 0.5);
  ASSERT_TRUE(f.saturation);
  EXPECT_EQ(f.saturation->axis, 1);
  EXPECT_DOUBLE_EQ(f.saturation->level_mps2, 5.0);
  EXPECT_DOUBLE_EQ(f.self_test_gain, 0.2);
  EXPECT_DOUBLE_EQ(f.nack_rate, 0.01);
  const auto& g = rig.sim.devices[1].faults;
  ASSERT_TRUE(g.stuck);
  EXPECT_EQ(g.stuck->axis, 2);
  EXPECT_DOUBLE_EQ(g.stuck->value_mps2, -1);
  EXPECT_FALSE(g.saturation);
  EXPECT_DOUBLE_EQ(g.self_test_gain, 1.0);
  EXPECT_DOUBLE_EQ(g.nack_rate, 0.0);
  const auto& h = rig.sim.devices[2].faults;  // no "faults": a healthy part
  EXPECT_FALSE(h.stuck);
  EXPECT_FALSE(h.saturation);
  EXPECT_DOUBLE_EQ(h.self_test_gain, 1.0);
  EXPECT_DOUBLE_EQ(h.nack_rate, 0.0);
}

TEST(FaultKnobs, TheRigConfigRefusesBadFaultsSayingWhereAndWhat) {
  const json doc = json::parse(R"({
    "kind": "sim",
    "devices": [{"bus": "i2c-1", "address": "0x68", "model": "mpu9250",
                 "faults": {"stuck": {"axis": "w", "value_mps2": 0.5}, "saturation": {"axis": "y", "level_mps2": 0},
                            "self_test_gain": -0.5, "nack_rate": 1.5, "stuk": {}}},
                {"bus": "i2c-1", "address": "0x69", "model": "mpu9250", "faults": {"stuck": {"value_mps2": 1}}},
                {"bus": "i2c-1", "address": "0x6a", "model": "lsm9ds1", "faults": 3}]
  })");
  std::map<std::string, std::string> issues;
  try {
    config::parse_rig_config(doc, "bad.json");
    FAIL() << "accepted";
  } catch (const config::ConfigError& e) {
    for (const auto& i : e.issues()) {
      EXPECT_EQ(i.file, "bad.json");
      issues[i.pointer] = i.message;
    }
  }
  auto has = [&](const std::string& pointer, const std::string& text) {
    ASSERT_TRUE(issues.count(pointer)) << pointer;
    EXPECT_NE(issues[pointer].find(text), std::string::npos) << pointer << ": " << issues[pointer];
  };
  has("/devices/0/faults/stuck/axis", "\"x\"");
  has("/devices/0/faults/saturation/level_mps2", "> 0");
  has("/devices/0/faults/self_test_gain", "≥ 0");
  has("/devices/0/faults/nack_rate", "≤ 1");
  ASSERT_TRUE(issues.count("/devices/0/faults/stuk"));
  has("/devices/1/faults/stuck/axis", "");  // required
  ASSERT_TRUE(issues.count("/devices/2/faults"));
  EXPECT_EQ(issues.size(), 7u);
}

// A stuck axis reads its constant at every stop: its stop means span nothing (stuck_x = 0), it shows
// no noise (noise_density_x = 0 passes, nothing is NaN), and the other DUTs are judged as usual.
TEST(FaultKnobs, AStuckAxisFailsStuckOfThatAxis) {
  const auto recipe = four_dut_recipe();
  auto rig = rig_for(recipe);
  rig.sim.devices[0].faults.stuck = config::StuckAxisFault{0, 0.5};  // dut1 x
  rig.sim.devices[2].faults.stuck = config::StuckAxisFault{2, -3.0};  // dut5 z
  const auto run = e2e::screen(recipe, rig, "stuck");
  const auto& m = by_id(run.report, "dut1");
  const auto& l = by_id(run.report, "dut5");
  EXPECT_EQ(m.outcome, sequencer::Outcome::fail);
  EXPECT_EQ(l.outcome, sequencer::Outcome::fail);
  EXPECT_TRUE(failed(m).count("stuck_x")) << messages(m);
  EXPECT_TRUE(failed(l).count("stuck_z")) << messages(l);
  EXPECT_FALSE(failed(m).count("stuck_y"));
  EXPECT_FALSE(failed(m).count("stuck_z"));
  EXPECT_FALSE(failed(l).count("stuck_x"));
  EXPECT_FALSE(failed(l).count("stuck_y"));
  const auto& c = check(m, "stuck_x");
  EXPECT_EQ(c.value, 0.0);  // the same code at all 48 stops
  EXPECT_EQ(c.comparison, ">=");
  EXPECT_EQ(c.limit, 0.5);
  EXPECT_EQ(c.units, "1");
  EXPECT_TRUE(c.segment.empty());
  EXPECT_NE(c.message.find("does not follow gravity"), std::string::npos) << c.message;
  EXPECT_NE(c.message.find("+0.500 at"), std::string::npos) << c.message;
  EXPECT_NEAR(check(l, "stuck_z").value, 0.0, 1e-12);
  // A 2g sweep of the other axes: their response is the sensitivity, 1 on a typical part.
  EXPECT_NEAR(check(m, "stuck_y").value, 1.0, 0.01);
  // The dead axis has no noise; nothing downstream turns that into NaN.
  EXPECT_LT(check(m, "noise_density_x").value, 1e-6);  // rounding of a constant's std
  EXPECT_TRUE(check(m, "noise_density_x").passed);
  EXPECT_GT(check(m, "noise_density_y").value, 100);
  for (const auto* d : {&m, &l})
    for (const auto& k : d->checks)
      if (k.name.rfind("bias_", 0) != 0 && k.name.rfind("sensitivity_", 0) != 0 && k.name.rfind("cross_axis_", 0) != 0) {  // the fit was refused: NaN, FAIL
        EXPECT_TRUE(std::isfinite(k.value)) << k.name << ": " << k.message;
      }
  // A stuck axis is flat everywhere: not clipping (saturation_x says why it cannot tell).
  EXPECT_TRUE(check(m, "saturation_x").passed);
  EXPECT_NE(check(m, "saturation_x").message.find("does not vary at any stop"), std::string::npos);
  expect_healthy(by_id(run.report, "dut2"));
  expect_healthy(by_id(run.report, "dut6"));
  // The report carries the new checks in the shared shape.
  const auto j = sequencer::to_json(run.report)["devices"][0]["checks"];
  bool seen = false;
  for (const auto& k : j)
    if (k["name"] == "stuck_x") {
      seen = true;
      EXPECT_TRUE(k["segment"].is_null());
      EXPECT_EQ(k["comparison"], ">=");
      EXPECT_FALSE(k["passed"].get<bool>());
    }
  EXPECT_TRUE(seen);
}

// y clipping at ±5 m/s² (≈ 0.51 g): in the Z sweep y = g·sin θ lies beyond the clip at 45..135° and
// 225..315°, 14 stops that read one code; at 30° (4.91 m/s², 5 σ below the clip) and in the Y sweep
// (y ≈ 0) it is live.
TEST(FaultKnobs, AClippingAxisFailsSaturationOfThatAxis) {
  const auto recipe = four_dut_recipe();
  auto rig = rig_for(recipe);
  rig.sim.devices[0].faults.saturation = config::SaturationFault{1, 5.0};  // dut1 y
  rig.sim.devices[2].faults.saturation = config::SaturationFault{1, 5.0};  // dut5 y
  const auto run = e2e::screen(recipe, rig, "saturation");
  for (const char* id : {"dut1", "dut5"}) {
    const auto& d = by_id(run.report, id);
    EXPECT_EQ(d.outcome, sequencer::Outcome::fail) << id;
    EXPECT_TRUE(failed(d).count("saturation_y")) << id << "\n" << messages(d);
    EXPECT_FALSE(failed(d).count("saturation_x")) << id;
    EXPECT_FALSE(failed(d).count("saturation_z")) << id;
    const auto& c = check(d, "saturation_y");
    EXPECT_EQ(c.value, 14.0) << c.message;
    EXPECT_EQ(c.comparison, "<=");
    EXPECT_EQ(c.limit, 0.0);
    EXPECT_EQ(c.units, "stops");
    EXPECT_NE(c.message.find("Z 45°, Z 60°, Z 75°, Z 90°, Z 105°, Z 120°, … (14 stops)"), std::string::npos)
        << c.message;
    EXPECT_NE(c.message.find("+5.000 m/s² at Z 45°"), std::string::npos) << c.message;
    // The clipped stop means span 2 × 5 m/s² of the 2g the geometry gives: 0.51, just still "following".
    EXPECT_NEAR(check(d, "stuck_y").value, 10.0 / (2 * recipe.gravity_mps2), 2e-3);
  }
  expect_healthy(by_id(run.report, "dut2"));
  expect_healthy(by_id(run.report, "dut6"));
}

// The self-test response × 0.3 (MPU-9250: ratio to the factory trim ≈ 0.27..0.33, window 0.5..1.5)
// and × 3 (LSM9DS1: 1650, −1800, 2100 mg against 70..1500 mg): every axis fails its own self-test
// check, and nothing else fails. At power-up the table is at 37°: x reads 0.80 g and z 0, so x + 1.65 g
// and z + 2.1 g clip at the ±2 g of the test range (x would read 1.2 g, inside the window: the
// saturation, not the window, fails it), y (0.60 g − 1.8 g) does not.
TEST(FaultKnobs, AWeakOrStrongSelfTestFailsSelfTestPerAxis) {
  const auto recipe = four_dut_recipe();
  ASSERT_TRUE(recipe.spec.self_test);  // the default: part of every screening
  auto rig = rig_for(recipe);
  rig.sim.devices[0].faults.self_test_gain = 0.3;  // dut1
  rig.sim.devices[2].faults.self_test_gain = 3.0;  // dut5
  const auto run = e2e::screen(recipe, rig, "selftest-gain");
  const std::set<std::string> all_three{"self_test_x", "self_test_y", "self_test_z"};
  const auto& m = by_id(run.report, "dut1");
  const auto& l = by_id(run.report, "dut5");
  EXPECT_EQ(failed(m), all_three) << messages(m);
  EXPECT_EQ(failed(l), all_three) << messages(l);
  ASSERT_TRUE(m.self_test && l.self_test);
  EXPECT_FALSE(m.self_test->passed);
  EXPECT_FALSE(l.self_test->passed);
  for (int k = 0; k < 3; ++k) {
    const auto& c = check(m, std::string("self_test_") + "xyz"[k]);
    ASSERT_TRUE(c.range);
    const double factory = (*c.range)[1] / 1.5;  // the window is 0.5..1.5 × the factory response
    EXPECT_NEAR(c.value / factory, 0.3, 0.035) << c.message;
  }
  EXPECT_NEAR(check(l, "self_test_y").value, 1800 * kMg, 15 * kMg);
  EXPECT_EQ(l.self_test->saturated, (std::array<bool, 3>{true, false, true}));
  for (const char* n : {"self_test_x", "self_test_z"})
    EXPECT_NE(check(l, n).message.find("saturated (no measurement)"), std::string::npos) << check(l, n).message;
  for (const char* id : {"dut2", "dut6"}) {
    const auto& d = by_id(run.report, id);
    expect_healthy(d);
    for (const auto& n : all_three) EXPECT_TRUE(check(d, n).passed) << check(d, n).message;
  }
}

// An intermittent contact: any NACK during a DUT's screening makes it ERROR (no retry: a production
// line must retest it, not trust it), naming the failed transaction; the other DUTs, on the same bus,
// are judged as usual. The NACKs come from the sim seed: the same run fails at the same transfer.
TEST(FaultKnobs, AnIntermittentNackMakesThatDutAnErrorAndTheOthersAreJudged) {
  const auto recipe = four_dut_recipe();
  auto rig = rig_for(recipe);
  rig.sim.devices[0].faults.nack_rate = 2e-4;  // dut1: about one transfer in 5000, mid-sweep
  rig.sim.devices[2].faults.nack_rate = 0.01;  // dut5: one in 100, fails at once
  const auto run = e2e::screen(recipe, rig, "nack");
  const auto& m = by_id(run.report, "dut1");
  const auto& l = by_id(run.report, "dut5");
  for (const auto* d : {&m, &l}) {
    EXPECT_EQ(d->outcome, sequencer::Outcome::error) << d->spec.id;
    EXPECT_NE(d->error.find("no acknowledge (simulated intermittent contact, transfer #"), std::string::npos)
        << d->error;
    EXPECT_NE(d->error.find("i2c-1"), std::string::npos) << d->error;
    EXPECT_NE(d->error.find(tr::hal::hex8(d->spec.address)), std::string::npos) << d->error;
    EXPECT_TRUE(d->checks.empty());  // no verdict on the part
  }
  // dut5 NACKs in its self-test, before any stop; dut1 in the sweep: its stops so far are reported.
  EXPECT_NE(l.error.find("self-test"), std::string::npos) << l.error;
  size_t stops = 0;
  for (const auto& s : m.analysis.segments) stops += s.stops.size();
  EXPECT_GT(stops, 0u) << m.error;
  EXPECT_LT(stops, 48u) << m.error;
  EXPECT_NE(m.error.find("reading the FIFO: I2C i2c-1 address 0x68 register 0x74: no acknowledge"), std::string::npos)
      << m.error;
  expect_healthy(by_id(run.report, "dut2"));
  expect_healthy(by_id(run.report, "dut6"));
  EXPECT_EQ(run.report.outcome, sequencer::Outcome::error);
  EXPECT_EQ(sequencer::exit_code(run.report.outcome), 3);
  const auto again = e2e::screen(recipe, rig, "nack-again");
  EXPECT_EQ(by_id(again.report, "dut1").error, m.error);
  EXPECT_EQ(by_id(again.report, "dut5").error, l.error);
}

// ST's window (70..1500 mg on |on − off|) is wide against this part's typical 550, 600, 700 mg: a
// weak self-test fails only below ≈ 0.13× (x) — 0.3× (165..210 mg) is an in-window part for the
// LSM9DS1, while the MPU-9250's 0.5..1.5 × factory trim fails it.
TEST(FaultKnobs, TheLsm9ds1WindowTakesAThirdOfTheTypicalResponse) {
  const auto recipe = four_dut_recipe();
  auto rig = rig_for(recipe);
  rig.sim.devices[2].faults.self_test_gain = 0.3;  // dut5
  rig.sim.devices[3].faults.self_test_gain = 0.1;  // dut6
  const auto run = e2e::screen(recipe, rig, "selftest-lsm");
  const auto& weak = by_id(run.report, "dut5");
  EXPECT_EQ(weak.outcome, sequencer::Outcome::pass) << messages(weak);
  EXPECT_NEAR(check(weak, "self_test_x").value, 165 * kMg, 10 * kMg);
  const auto& dead = by_id(run.report, "dut6");
  EXPECT_FALSE(check(dead, "self_test_x").passed) << check(dead, "self_test_x").message;  // 55 mg
  EXPECT_FALSE(check(dead, "self_test_y").passed) << check(dead, "self_test_y").message;  // 60 mg
  EXPECT_NEAR(check(dead, "self_test_x").value, 55 * kMg, 10 * kMg);
}
