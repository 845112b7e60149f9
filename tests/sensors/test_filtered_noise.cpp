// The chip's noise through the chip's filter: white at the internal rate, a first-order low-pass,
// decimated to the output rate. The lag-1 autocorrelation and the std of the output samples
// against the filter's theoretical response, on the FilteredNoise itself and through the drivers.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "chip_bench.hpp"
#include "sim/error_model.hpp"
#include "sim/lsm9ds1_model.hpp"
#include "sim/mpu9250_model.hpp"

using namespace tr;
using config::ChipModel;

namespace {

struct Stats {
  Eigen::Vector3d std = Eigen::Vector3d::Zero();
  double lag1 = 0;  // pooled over the axes
};

Stats stats(const std::vector<Eigen::Vector3d>& x) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : x) mean += v;
  mean /= double(x.size());
  Eigen::Vector3d ss = Eigen::Vector3d::Zero();
  double c0 = 0, c1 = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const Eigen::Vector3d d = x[i] - mean;
    ss += d.cwiseAbs2();
    c0 += d.squaredNorm();
    if (i + 1 < x.size()) c1 += d.dot(x[i + 1] - mean);
  }
  Stats s;
  s.std = (ss / double(x.size() - 1)).cwiseSqrt();
  s.lag1 = c1 / c0;
  return s;
}

// exp(−2π·BW/ODR): the analogue single pole's autocorrelation one output period apart.
double theory_lag1(double bw_hz, double odr_hz) { return std::exp(-2 * M_PI * bw_hz / odr_hz); }

}  // namespace

// The figures: a first-order low-pass sampled at 100 Hz has lag-1 0.73 at 5 Hz and 0.08 at 41 Hz.
TEST(FilteredNoise, TheoreticalLag1OfTheMpuSettings) {
  sim::FilteredNoise n;
  n.start(1, 0, 1000, 10, 5, 1.0);
  EXPECT_NEAR(n.output_lag1(), 0.7304, 1e-4);
  n.start(1, 0, 1000, 10, 41, 1.0);
  EXPECT_NEAR(n.output_lag1(), 0.0761, 1e-4);
  EXPECT_NEAR(n.pole(), std::exp(-2 * M_PI * 41 / 1000), 1e-15);
}

// 200 000 output samples (2 M internal ticks): ρ̂₁ has a standard error of √((1−ρ²)/n) ≤ 0.0023
// per axis, the std ≈ 0.3 %.
TEST(FilteredNoise, OutputStdAndLag1MatchTheFilterAtTwoBandwidths) {
  for (double bw : {5.0, 41.0}) {
    sim::FilteredNoise n;
    n.start(42, 0, 1000, 10, bw, 0.01);
    std::vector<Eigen::Vector3d> x;
    for (uint64_t k = 0; k < 200000; ++k) x.push_back(n.at(k));
    const Stats s = stats(x);
    EXPECT_NEAR(s.lag1, theory_lag1(bw, 100), 0.006) << bw;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.std[a], 0.01, 0.01 * 0.015) << bw << " axis " << a;
  }
}

TEST(FilteredNoise, DeterministicAndIndependentOfTheReadPattern) {
  sim::FilteredNoise every, sparse, again;
  every.start(9, 3, 1000, 10, 5, 1.0);
  sparse.start(9, 3, 1000, 10, 5, 1.0);
  again.start(9, 3, 1000, 10, 5, 1.0);
  std::vector<Eigen::Vector3d> all;
  for (uint64_t k = 0; k < 1000; ++k) all.push_back(every.at(k));
  for (uint64_t k = 0; k < 1000; k += 37) EXPECT_EQ(sparse.at(k), all[k]) << k;
  EXPECT_EQ(again.at(999), all[999]);
  EXPECT_EQ(again.at(10), all[10]);  // going back recomputes from the run's start: same values
  // Another run number (a re-enable) or another seed is another stream.
  sim::FilteredNoise other_run, other_seed;
  other_run.start(9, 4, 1000, 10, 5, 1.0);
  other_seed.start(10, 3, 1000, 10, 5, 1.0);
  EXPECT_NE(other_run.at(5), all[5]);
  EXPECT_NE(other_seed.at(5), all[5]);
}

TEST(FilteredNoise, StationaryFromTheFirstSample) {
  // y[0] is drawn from the stationary law: the first sample's spread over many runs is σ.
  double ss = 0;
  constexpr int runs = 20000;
  for (int r = 0; r < runs; ++r) {
    sim::FilteredNoise n;
    n.start(5, uint64_t(r), 1000, 10, 5, 1.0);
    ss += n.at(0).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(ss / (3 * runs)), 1.0, 0.015);
}

// Through the real drivers and register models, as the sequencer reads them (polled at 1 ms).
TEST(FilteredNoise, Mpu9250AtFiveAnd41HzThroughTheDriver) {
  for (double bw : {5.0, 41.0}) {
    test::ChipBench rig(test::device(ChipModel::mpu9250, 300));
    const auto applied = rig.bring_up({2, 100, bw});
    ASSERT_DOUBLE_EQ(applied.bandwidth_hz, bw);
    ASSERT_DOUBLE_EQ(applied.odr_hz, 100);
    const auto& m = rig.model<sim::Mpu9250Model>();
    EXPECT_NEAR(m.noise_lag1(), theory_lag1(bw, 100), 1e-12);
    std::vector<Eigen::Vector3d> x;
    for (int i = 0; i < 40000; ++i) x.push_back(rig.next_sample());
    const Stats s = stats(x);
    EXPECT_NEAR(s.lag1, theory_lag1(bw, 100), 0.012) << bw;
    const double sigma = 300e-6 * test::kG * std::sqrt(M_PI / 2 * bw);
    EXPECT_DOUBLE_EQ(m.noise_sigma_mps2(), sigma);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.std[a], sigma, 0.03 * sigma) << bw << " axis " << a;
    std::printf("mpu9250 BW %g Hz at 100 Hz: lag-1 %.4f (theory %.4f), std %.5f %.5f %.5f m/s^2 (ND*sqrt(ENBW) %.5f)\n",
                bw, s.lag1, theory_lag1(bw, 100), s.std[0], s.std[1], s.std[2], sigma);
  }
}

TEST(FilteredNoise, Lsm9ds1AtItsOdrBehindTheAntiAliasingFilter) {
  // ODR 119 Hz with BW_XL 50 Hz (the driver's choice for 100 Hz), and 952 Hz with 50 Hz.
  for (double rate : {100.0, 952.0}) {
    test::ChipBench rig(test::device(ChipModel::lsm9ds1, 200));
    const auto applied = rig.bring_up({2, rate, 50.0});
    const auto& m = rig.model<sim::Lsm9ds1Model>();
    EXPECT_NEAR(m.noise_lag1(), theory_lag1(applied.bandwidth_hz, applied.odr_hz), 1e-12);
    std::vector<Eigen::Vector3d> x;
    for (int i = 0; i < 40000; ++i) x.push_back(rig.next_sample());
    const Stats s = stats(x);
    EXPECT_NEAR(s.lag1, theory_lag1(applied.bandwidth_hz, applied.odr_hz), 0.012) << rate;
    const double sigma = 200e-6 * test::kG * std::sqrt(M_PI / 2 * applied.bandwidth_hz);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.std[a], sigma, 0.03 * sigma) << rate << " axis " << a;
    std::printf("lsm9ds1 BW %g Hz at %g Hz: lag-1 %.4f (theory %.4f)\n", applied.bandwidth_hz, applied.odr_hz, s.lag1,
                theory_lag1(applied.bandwidth_hz, applied.odr_hz));
  }
}

// Reading every sample or only every 7th period gives the same values for the samples both see.
TEST(FilteredNoise, ChipSamplesDoNotDependOnHowOftenTheyAreRead) {
  test::ChipBench a(test::device(ChipModel::mpu9250, 300)), b(test::device(ChipModel::mpu9250, 300));
  a.bring_up({2, 100, 5.0});
  b.bring_up({2, 100, 5.0});
  std::vector<Eigen::Vector3d> every;
  for (int i = 0; i < 71; ++i) every.push_back(a.next_sample());
  const Eigen::Vector3d first = b.next_sample();
  EXPECT_EQ(first, every[0]);
  for (int j = 1; j <= 10; ++j) {
    b.clock.advance(std::chrono::milliseconds(70));
    EXPECT_EQ(b.acc->read_mps2(), every[7 * j]) << j;
  }
}
