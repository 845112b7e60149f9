// A whole screening on the real kernel, the way `tumblerig run` does it: rig config + recipe JSON
// files → config::load_* → check_rig_against_recipe → station::build_station (kind "linux":
// libgpiod lines on gpio-sim, I2cDevBus on i2c-stub, PreciseClock, try_realtime) →
// sequencer::run_screening → report.json + capture.csv, which are then checked for real values.
// The STEP lateness the report measured is printed as "kernel_abi: lateness ..." (run.sh repeats
// that line at the end of its output). It is reported, not asserted against a wall-clock bound:
// under qemu TCG/icount guest time is virtual and says nothing about a real board.
//
// What stands in for the hardware, and how:
//  - Turntable: STEP/DIR/ENABLE on gpio-sim bank0, looked up by line name on the chip given by its
//    label ("tumblerig-sim"). No home line: homing declares position 0. Nothing watches the pins
//    here (test_rig_gpiod.cpp does that); the report's edge counts are checked against the plan.
//  - MPU-9250: i2c-stub at 0x68, static register memory. Preloaded: WHO_AM_I 0x71, PWR_MGMT_1 0,
//    INT_STATUS 0x01 (RAW_DATA_RDY, never cleared: every poll is "ready"), ACCEL_*OUT for stop 0.
//    Between stops, RunOptions::on_stop writes the next stop's accel bytes (gravity turning in the
//    DUT's x-y plane, as in a Z segment), so every stop has its own, exactly known mean.
//  - H_RESET: Mpu9250::reset() writes 0x80 to PWR_MGMT_1, sleeps 100 ms and fails if bit 7 still
//    reads 1; on a real chip it self-clears, on i2c-stub a written 0x80 stays. A helper thread
//    (own I2cDevBus fd, normal priority) polls PWR_MGMT_1 every 1 ms and clears bit 7 the first
//    time it sees it set, then exits. 100 ms is ~100 polls of margin.
//  - Operator: changeover "remount" asks once, before the first (only) segment, on std::cin.
//    For the run, fd 0 is a pipe holding "\n" (then EOF: a second question would be a RigFault,
//    visible in the report); the console is restored afterwards.
//  - Real time: build_station() makes its calling thread SCHED_FIFO 50 (+ mlockall), so the
//    station is built, run and destroyed on its own std::thread; the test thread stays normal.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "config/recipe_parser.hpp"
#include "config/rig_config_parser.hpp"
#include "guest_env.hpp"
#include "hal/i2c.hpp"
#include "hal/linux/i2cdev_bus.hpp"
#include "sequencer/screening.hpp"
#include "station/build_station.hpp"

namespace tr::kernel_test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// MPU-9250 registers the driver reads or polls (sensors/mpu9250_registers.hpp).
constexpr uint8_t kPwrMgmt1 = 0x6B, kHReset = 0x80, kIntStatus = 0x3A, kAccelXoutH = 0x3B, kWhoAmI = 0x75;
constexpr double kLsbPerG = 16384.0;         // ±2 g
constexpr double kStandardGravity = 9.80665;  // the driver's m/s² per g

// The schedule: 2 microsteps/deg, approach +1 by 2°. x is along +g at 0°, y at 90°, so eq. 2 takes
// their offsets from aligned stops (z, along the rotation axis in a Z segment, is never aligned:
// its "offset" is −g, as for any Z-only recipe; the limits only see spreads).
const std::vector<double> kStops = {0, 45, 90};
constexpr int kSamples = 5;
constexpr long long kStepsPerDeg = 2;  // 360 full steps/rev · 2 microsteps / 360°
constexpr long long kApproachDeg = 2;

struct Raw {
  int16_t x, y, z;
};
// Gravity in the DUT frame at table angle θ in a Z segment: it turns in the x-y plane.
Raw raw_at(double angle_deg) {
  const double t = angle_deg * M_PI / 180.0;
  return {static_cast<int16_t>(std::lround(kLsbPerG * std::cos(t))), static_cast<int16_t>(std::lround(kLsbPerG * std::sin(t))), 0};
}
void load_accel(hal::I2cDevice& dev, Raw r) {
  const int16_t v[3] = {r.x, r.y, r.z};
  for (int i = 0; i < 3; ++i) {
    dev.write(static_cast<uint8_t>(kAccelXoutH + 2 * i), static_cast<uint8_t>(static_cast<uint16_t>(v[i]) >> 8));
    dev.write(static_cast<uint8_t>(kAccelXoutH + 2 * i + 1), static_cast<uint8_t>(static_cast<uint16_t>(v[i]) & 0xFF));
  }
}

// Plays the self-clearing H_RESET bit of PWR_MGMT_1 once.
class HResetClearer {
 public:
  HResetClearer() : thread_([this] { run(); }) {}
  ~HResetClearer() {
    stop_ = true;
    thread_.join();
  }
  int cleared() const { return cleared_; }
  std::string error() const { return error_; }

 private:
  void run() {
    try {
      hal::I2cDevBus bus(kI2cBus);
      hal::I2cDevice dev(bus, kStubMpu);
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      while (!stop_ && std::chrono::steady_clock::now() < give_up) {
        const uint8_t v = dev.read(kPwrMgmt1);
        if (v & kHReset) {
          dev.write(kPwrMgmt1, static_cast<uint8_t>(v & ~kHReset));
          ++cleared_;
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    } catch (const std::exception& e) {
      error_ = e.what();
    }
  }
  std::atomic<bool> stop_{false};
  std::atomic<int> cleared_{0};
  std::string error_;
  std::thread thread_;
};

// fd 0 reads `text` then EOF for the lifetime of this object; std::cin follows (sync_with_stdio).
class StdinFrom {
 public:
  explicit StdinFrom(const std::string& text) {
    int p[2];
    if (::pipe(p) != 0) throw std::runtime_error("pipe");
    if (::write(p[1], text.data(), text.size()) != static_cast<ssize_t>(text.size())) throw std::runtime_error("write pipe");
    ::close(p[1]);
    saved_ = ::dup(0);
    ::dup2(p[0], 0);
    ::close(p[0]);
    std::cin.clear();
    std::clearerr(stdin);
  }
  ~StdinFrom() {
    if (saved_ >= 0) {
      ::dup2(saved_, 0);
      ::close(saved_);
    }
    std::cin.clear();
    std::clearerr(stdin);
  }

 private:
  int saved_ = -1;
};

json rig_json() {
  auto line = [](const char* name) { return json{{"chip", kBankLabel}, {"name", name}}; };
  json enable = line("ENABLE");
  enable["active_low"] = true;
  return {{"kind", "linux"},
          {"station", "qemu-guest"},
          {"table",
           {{"step", line("STEP")},
            {"dir", line("DIR")},
            {"enable", enable},
            {"full_steps_per_rev", 360},
            {"microsteps", 2},
            {"gear_ratio", 1},
            {"max_speed_deg_s", 90},
            {"accel_deg_s2", 360},
            {"step_high_us", 5},
            {"dir_setup_us", 5},
            {"enable_settle_ms", 2},
            {"approach_direction", 1},
            {"approach_deg", kApproachDeg},
            // reported, not bounded: TCG/icount lateness is virtual and may exceed 2 ms
            {"max_lateness_us", 200000},
            {"max_travel_deg", 180}}},
          {"changeover", "remount"},
          {"buses", {{"i2c-0", kI2cBus}}}};
}

json recipe_json() {
  return {{"name", "kernel_abi_screening"},
          {"devices", json::array({{{"id", "mpu"}, {"model", "mpu9250"}, {"bus", "i2c-0"}, {"address", "0x68"}}})},
          {"gravity_mps2", 9.8123},
          {"segments", json::array({{{"axis", "Z"}, {"angles_deg", kStops}}})},
          {"capture", {{"samples", kSamples}, {"rate_hz", 100}, {"mode", "poll"}, {"settle_s", 0.05}}},
          {"limits", {{"g_norm_std_max_mps2", 1.0}, {"g_norm_corrected_std_max_mps2", 1.0}}},
          // The self-test is on by default, but i2c-stub is a register file: setting the ST bits
          // changes no output, so the chip's self-test could only fail here. This test is about the
          // kernel ABI of a whole screening, not the part, so it turns the self-test off.
          {"spec", {{"self_test", false}}}};
}

void write_json(const std::string& path, const json& j) {
  std::ofstream f(path);
  f << j.dump(2) << '\n';
  ASSERT_TRUE(f.flush()) << path;
}

// Edges the turntable issues per stop: every stop is approached moving +; the first (from the
// declared 0 with no direction yet, slack not taken up) goes past by approach_deg and back.
std::vector<long long> expected_edges() {
  std::vector<long long> e;
  long long pos = 0;
  int last_dir = 0;
  for (double a : kStops) {
    const long long target = std::llround(a * kStepsPerDeg);
    const long long over = kApproachDeg * kStepsPerDeg;
    const long long delta = target - pos;
    const bool slack = last_dir == 1;
    if (delta == 0 && slack) {
      e.push_back(0);
    } else if (delta > 0 && (slack || delta >= over)) {
      e.push_back(delta);
    } else {
      e.push_back(std::llabs(target - over - pos) + over);
    }
    pos = target;
    last_dir = 1;
  }
  return e;
}

TEST(KernelScreening, WholeLinuxScreeningReportsMeasuredLateness) {
  TR_REQUIRE_GUEST();
  const std::string rig_path = "/tmp/kernel_rig.json", recipe_path = "/tmp/kernel_recipe.json", out = "/tmp/run";
  write_json(rig_path, rig_json());
  write_json(recipe_path, recipe_json());
  fs::remove_all(out);
  fs::create_directories(out);

  // Preload the stub through the project's own backend.
  hal::I2cDevBus bus(kI2cBus);
  hal::I2cDevice mpu(bus, kStubMpu);
  mpu.write(kWhoAmI, 0x71);
  mpu.write(kPwrMgmt1, 0x00);
  mpu.write(kIntStatus, 0x01);
  load_accel(mpu, raw_at(kStops[0]));

  const auto rig = config::load_rig_config(rig_path);
  const auto recipe = config::load_recipe(recipe_path);
  config::check_rig_against_recipe(rig, recipe);

  sequencer::RunRecord rep;
  std::exception_ptr failure;
  std::string realtime;
  int stops_seen = 0;
  int h_reset_clears = 0;
  std::string h_reset_error;
  const auto t0 = std::chrono::steady_clock::now();
  {
    HResetClearer clearer;
    StdinFrom operator_enter("\n");
    std::thread run([&] {
      try {
        auto station = station::build_station(rig, recipe);
        realtime = station.realtime;
        sequencer::RunOptions opt;
        opt.out_dir = out;
        opt.replace_outputs = true;  // the guest's folder may hold an earlier attempt's outputs
        opt.progress = false;
        opt.on_stop = [&](int done) {
          stops_seen = done;
          if (done < static_cast<int>(kStops.size())) load_accel(mpu, raw_at(kStops[done]));
        };
        rep = sequencer::run_screening(recipe, station, opt);
      } catch (...) {
        failure = std::current_exception();
      }
    });
    run.join();
    h_reset_clears = clearer.cleared();
    h_reset_error = clearer.error();
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (failure) {
    try {
      std::rethrow_exception(failure);
    } catch (const std::exception& e) {
      FAIL() << "build_station/run_screening threw: " << e.what();
    }
  }
  EXPECT_EQ(h_reset_clears, 1) << "H_RESET seen and cleared once by the helper " << h_reset_error;
  EXPECT_EQ(stops_seen, static_cast<int>(kStops.size()));

  std::ifstream rf(out + "/report.json");
  ASSERT_TRUE(rf) << "no report.json";
  const json r = json::parse(rf);
  EXPECT_EQ(r.value("outcome", ""), "PASS") << r.value("error", "") << "\n" << r.dump(2);
  EXPECT_EQ(r["rig"]["kind"], "linux");
  EXPECT_EQ(r["rig"]["station"], "qemu-guest");

  // Motion: the real clock, every planned edge issued and measured.
  const json& m = r.at("motion");
  EXPECT_EQ(m.value("clock", ""), "monotonic");
  ASSERT_TRUE(m.contains("realtime"));
  EXPECT_EQ(m["realtime"], realtime);
  EXPECT_EQ(realtime, "SCHED_FIFO priority 50, memory locked") << "root in the guest";
  const json& t = m.at("table");
  const auto want = expected_edges();
  ASSERT_EQ(t["moves"].size(), kStops.size());
  long long sum_edges = 0, sum_planned = 0;
  for (size_t i = 0; i < kStops.size(); ++i) {
    const json& mv = t["moves"][i];
    EXPECT_EQ(mv["angle_deg"].get<double>(), kStops[i]);
    EXPECT_EQ(mv["edges"].get<long long>(), want[i]) << "move " << i;
    EXPECT_EQ(mv["lateness_us"]["count"].get<long long>(), mv["edges"].get<long long>()) << "move " << i;
    sum_edges += mv["edges"].get<long long>();
    sum_planned += want[i];
  }
  EXPECT_EQ(want, (std::vector<long long>{2 * kApproachDeg * kStepsPerDeg, 45 * kStepsPerDeg, 45 * kStepsPerDeg}));
  EXPECT_EQ(t["moves"][0]["steps"].get<long long>(), 0) << "0 → 0 via −2° (approach overshoot)";
  EXPECT_EQ(t["total_edges"].get<long long>(), sum_planned) << "no homing edges without a home line";
  EXPECT_EQ(sum_edges, sum_planned);
  const json& lat = t.at("lateness_us");
  EXPECT_EQ(lat["count"].get<long long>(), sum_planned);
  for (const char* k : {"p50", "p99", "max"}) {
    ASSERT_TRUE(lat[k].is_number()) << k;
    EXPECT_GE(lat[k].get<double>(), 0.0) << k;
  }
  EXPECT_LE(lat["p50"].get<double>(), lat["p99"].get<double>());
  EXPECT_LE(lat["p99"].get<double>(), lat["max"].get<double>());
  EXPECT_EQ(t["late_edges"].get<long long>(), 0) << "none past max_lateness_us " << t["max_lateness_us"];
  EXPECT_FALSE(m.contains("flip"));

  // The device: every stop captured with the recipe's samples and the preloaded value.
  ASSERT_EQ(r["devices"].size(), 1u);
  const json& d = r["devices"][0];
  EXPECT_EQ(d["id"], "mpu");
  EXPECT_EQ(d["outcome"], "PASS") << d.value("error", "");
  EXPECT_EQ(d["odr_hz"].get<double>(), 100.0);
  ASSERT_EQ(d["segments"].size(), 1u);
  const json& stops = d["segments"][0]["stops"];
  ASSERT_EQ(stops.size(), kStops.size());
  const double k = kStandardGravity / kLsbPerG;
  for (size_t i = 0; i < kStops.size(); ++i) {
    EXPECT_EQ(stops[i]["samples"].get<int>(), kSamples) << "stop " << i;
    EXPECT_EQ(stops[i]["angle_deg"].get<double>(), kStops[i]);
    const Raw w = raw_at(kStops[i]);
    EXPECT_NEAR(stops[i]["mean_mps2"][0].get<double>(), w.x * k, 1e-9) << "stop " << i;
    EXPECT_NEAR(stops[i]["mean_mps2"][1].get<double>(), w.y * k, 1e-9) << "stop " << i;
    EXPECT_NEAR(stops[i]["mean_mps2"][2].get<double>(), 0.0, 1e-9) << "stop " << i;
    EXPECT_NEAR(stops[i]["g_norm_mps2"].get<double>(), kStandardGravity, 1e-3) << "stop " << i;
  }

  // capture.csv: header + one row per sample of every stop.
  std::ifstream cf(out + "/capture.csv");
  ASSERT_TRUE(cf) << "no capture.csv";
  std::string header, row;
  std::getline(cf, header);
  EXPECT_EQ(header, "device,segment,angle_deg,t_s,ax_mps2,ay_mps2,az_mps2");
  int rows = 0;
  while (std::getline(cf, row))
    if (!row.empty()) {
      ++rows;
      EXPECT_EQ(row.rfind("mpu,Z,", 0), 0u) << row;
    }
  EXPECT_EQ(rows, static_cast<int>(kStops.size()) * kSamples);

  std::ostringstream line;
  line << "kernel_abi: lateness p50 " << lat["p50"].get<double>() << " us, p99 " << lat["p99"].get<double>()
       << " us, max " << lat["max"].get<double>() << " us, count " << lat["count"].get<long long>()
       << " STEP edges (whole screening, guest CLOCK_MONOTONIC under qemu; " << realtime << "; rig_s "
       << r["timing"]["rig_s"].get<double>() << ", wall_s " << wall_s << ")";
  std::cout << "\n" << line.str() << std::endl;  // own line: the operator prompt before it has no newline
  for (size_t i = 0; i < kStops.size(); ++i) {
    const json& l = t["moves"][i]["lateness_us"];
    std::cout << "  move " << i << " to " << kStops[i] << " deg: " << l["count"] << " edges, p50 " << l["p50"] << " us, p99 "
              << l["p99"] << " us, max " << l["max"] << " us" << std::endl;
  }
}

}  // namespace
}  // namespace tr::kernel_test
