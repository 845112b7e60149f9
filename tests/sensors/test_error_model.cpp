// The simulated sensor error model, sample timeline and register file, on their own.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/chip_models.hpp"
#include "sim/error_model.hpp"
#include "sim/register_chip.hpp"
#include "sim/sim_clock.hpp"

using namespace tr;
using namespace std::chrono_literals;

TEST(StandardNormal, CounterBasedAndUnitVariance) {
  EXPECT_EQ(sim::standard_normal(1, 42, 0), sim::standard_normal(1, 42, 0));
  EXPECT_NE(sim::standard_normal(1, 42, 0), sim::standard_normal(1, 42, 1));
  EXPECT_NE(sim::standard_normal(1, 42, 0), sim::standard_normal(2, 42, 0));
  constexpr int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int k = 0; k < n; ++k) {
    const double z = sim::standard_normal(5, static_cast<uint64_t>(k), 2);
    sum += z;
    sum2 += z * z;
    sum4 += z * z * z * z;
  }
  EXPECT_NEAR(sum / n, 0, 0.01);
  EXPECT_NEAR(sum2 / n, 1, 0.01);
  EXPECT_NEAR(sum4 / n, 3, 0.06);  // Gaussian kurtosis
}

TEST(ErrorModel, SigmaFromDensityAndFirstOrderEnbw) {
  sim::ErrorParams p;
  p.noise_ug_per_rthz = 300;
  const sim::ErrorModel m(p, 1);
  EXPECT_DOUBLE_EQ(m.noise_sigma_mps2(41), 300e-6 * 9.80665 * std::sqrt(M_PI / 2 * 41));
  EXPECT_DOUBLE_EQ(sim::ErrorModel(sim::ErrorParams{}, 1).noise_sigma_mps2(41), 0);
}

TEST(ErrorModel, ScaleMisalignmentBias) {
  sim::ErrorParams p;
  p.misalignment_deg = {0, 0, 90};  // about z: x -> y
  p.scale_factor = {1, 2, 1};
  p.bias_mps2 = {0.5, 0, -0.5};
  const sim::ErrorModel m(p, 1);
  const Eigen::Vector3d a = m.sense(Eigen::Vector3d(1, 0, 0), 0, 0);
  EXPECT_NEAR(a.x(), 0.5, 1e-12);
  EXPECT_NEAR(a.y(), 2.0, 1e-12);
  EXPECT_NEAR(a.z(), -0.5, 1e-12);
}

TEST(ErrorModel, CrossAxisTermsAreOutputOnIPerForceAlongJ) {
  sim::ErrorParams p;
  p.scale_factor = {2, 1, 1};
  p.cross_axis_pct = {3, 0, 0, 0, -1, 0};  // xy 3 %, zx −1 %
  const sim::ErrorModel m(p, 1);
  // S = diag(s)·(I + C): a force along y shows on x as s_x·C_xy; along x on z as s_z·C_zx.
  const Eigen::Vector3d ay = m.sense(Eigen::Vector3d(0, 1, 0), 0, 0);
  EXPECT_NEAR(ay.x(), 2 * 0.03, 1e-12);
  EXPECT_NEAR(ay.y(), 1.0, 1e-12);
  EXPECT_NEAR(ay.z(), 0.0, 1e-12);
  const Eigen::Vector3d ax = m.sense(Eigen::Vector3d(1, 0, 0), 0, 0);
  EXPECT_NEAR(ax.x(), 2.0, 1e-12);
  EXPECT_NEAR(ax.z(), -0.01, 1e-12);
  EXPECT_NEAR(m.sensing_matrix()(0, 1), 0.06, 1e-12);
}

TEST(ErrorModel, NoiseIsPerSampleIndexNotPerCall) {
  sim::ErrorParams p;
  p.noise_ug_per_rthz = 300;
  const sim::ErrorModel m(p, 9);
  EXPECT_EQ(m.sense(Eigen::Vector3d::Zero(), 17, 0.1), m.sense(Eigen::Vector3d::Zero(), 17, 0.1));
  EXPECT_NE(m.sense(Eigen::Vector3d::Zero(), 17, 0.1), m.sense(Eigen::Vector3d::Zero(), 18, 0.1));
}

TEST(Quantize, RoundsAndClampsToInt16) {
  const auto r = sim::quantize(Eigen::Vector3d(1.26, -1.26, 1e9), 0.5);
  EXPECT_EQ(r[0], 3);
  EXPECT_EQ(r[1], -3);
  EXPECT_EQ(r[2], 32767);
  EXPECT_EQ(sim::quantize(Eigen::Vector3d(-1e9, 0, 0), 0.5)[0], -32768);
}

TEST(SampleTimeline, FirstSampleOnePeriodAfterStart) {
  sim::SampleTimeline t;
  EXPECT_EQ(t.count_at(hal::Nanos(1s)), 0u);
  t.start(hal::Nanos(5ms), 119);
  EXPECT_EQ(t.count_at(hal::Nanos(5ms)), 0u);
  EXPECT_EQ(t.count_at(t.time_of(1) - hal::Nanos(1)), 0u);
  EXPECT_EQ(t.count_at(t.time_of(1)), 1u);
  EXPECT_EQ(t.count_at(hal::Nanos(5ms) + hal::Nanos(1s)), 119u);
  EXPECT_EQ(t.count_at(hal::Nanos(5ms) + hal::Nanos(100s)), 11900u);
}

TEST(SampleTimeline, RestartContinuesGlobalIndices) {
  sim::SampleTimeline t;
  t.start(hal::Nanos(0), 100);
  t.start(hal::Nanos(105ms), 50);  // 10 samples of the first run
  EXPECT_EQ(t.global_index(1), 11u);
  t.stop(hal::Nanos(205ms));  // 5 more
  EXPECT_FALSE(t.running());
  t.start(hal::Nanos(300ms), 10);
  EXPECT_EQ(t.global_index(1), 16u);
}

TEST(RegisterChip, AutoIncrementWritesAndReads) {
  sim::RegisterChip chip;
  const std::array<uint8_t, 4> w{0x10, 0xA, 0xB, 0xC};
  chip.on_write(w);
  EXPECT_EQ(chip.peek(0x11), 0xB);
  std::array<uint8_t, 3> r{};
  const std::array<uint8_t, 1> ptr{0x10};
  chip.on_write(ptr);
  chip.on_read(r);
  EXPECT_EQ(r, (std::array<uint8_t, 3>{0xA, 0xB, 0xC}));
  EXPECT_EQ(chip.pointer(), 0x13);
  chip.poke(0xFF, 1);
  chip.poke(0x00, 2);
  const std::array<uint8_t, 1> top{0xFF};
  chip.on_write(top);
  std::array<uint8_t, 2> wrap{};
  chip.on_read(wrap);
  EXPECT_EQ(wrap, (std::array<uint8_t, 2>{1, 2}));  // the pointer wraps at 0xFF
}

TEST(ChipModels, FactoryBuildsEachModelWithDatasheetNoise) {
  sim::SimClock clock;
  auto force = [](hal::Nanos) { return Eigen::Vector3d(0, 0, 9.80665); };
  config::SimDeviceConfig cfg;
  cfg.bus = "i2c-1";
  cfg.address = 0x68;
  auto mpu = std::dynamic_pointer_cast<sim::Mpu9250Model>(sim::make_chip_model(cfg, clock, force, 1));
  ASSERT_TRUE(mpu);
  EXPECT_DOUBLE_EQ(mpu->errors().params().noise_ug_per_rthz, 300);
  cfg.model = config::ChipModel::lsm9ds1;
  auto lsm = std::dynamic_pointer_cast<sim::Lsm9ds1Model>(sim::make_chip_model(cfg, clock, force, 1));
  ASSERT_TRUE(lsm);
  EXPECT_DOUBLE_EQ(lsm->errors().params().noise_ug_per_rthz, sim::Lsm9ds1Model::kDefaultNoiseUgPerRtHz);
  cfg.noise_ug_per_rthz = 123;
  EXPECT_DOUBLE_EQ(sim::error_params(cfg).noise_ug_per_rthz, 123);
  EXPECT_THROW(sim::make_chip_model(cfg, clock, nullptr, 1), std::invalid_argument);
}

TEST(ChipModels, AbsentDeviceNacksEveryTransfer) {
  sim::SimClock clock;
  config::SimDeviceConfig cfg;
  cfg.bus = "i2c-1";
  cfg.address = 0x68;
  cfg.absent = true;
  auto chip = sim::make_chip_model(cfg, clock, [](hal::Nanos) { return Eigen::Vector3d::Zero(); }, 1);
  sim::SimI2cBus bus("i2c-1");
  bus.attach(0x68, chip);
  EXPECT_THROW(bus.read_register(0x68, 0x75), hal::I2cError);
  EXPECT_THROW(bus.write_register(0x68, 0x6B, 0), hal::I2cError);
}
