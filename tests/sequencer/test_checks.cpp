#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "sequencer/checks.hpp"

using namespace tr;
using namespace tr::sequencer;

namespace {
DeviceAnalysis two_segments(double std_z, double std_y, double corr_z, double corr_y) {
  DeviceAnalysis a;
  a.segments.resize(2);
  a.segments[0].axis = config::SweepAxis::Z;
  a.segments[0].g_norm.std = std_z;
  a.segments[0].g_norm_corrected = {9.81, corr_z};
  a.segments[1].axis = config::SweepAxis::Y;
  a.segments[1].g_norm.std = std_y;
  a.segments[1].g_norm_corrected = {9.90, corr_y};
  a.offsets_mps2 = {0.1, -0.4, 0.2};
  return a;
}
}  // namespace

TEST(Checks, EveryLimitAppliesToEverySegment) {
  config::Limits l;
  l.g_norm_std_max_mps2 = 0.3;
  l.g_norm_corrected_std_max_mps2 = 0.05;
  const auto c = judge(two_segments(0.22, 0.31, 0.01, 0.052), l, 9.8123);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].name, "g_norm_std");
  EXPECT_EQ(c[0].segment, "Z");
  EXPECT_TRUE(c[0].passed);
  EXPECT_EQ(c[1].name, "g_norm_corrected_std");
  EXPECT_TRUE(c[1].passed);
  EXPECT_EQ(c[2].segment, "Y");
  EXPECT_FALSE(c[2].passed);  // 0.31 > 0.3
  EXPECT_DOUBLE_EQ(c[2].value, 0.31);
  EXPECT_DOUBLE_EQ(c[2].limit, 0.3);
  EXPECT_FALSE(c[3].passed);  // 0.052 > 0.05
  EXPECT_FALSE(all_passed(c));
}

TEST(Checks, OptionalLimitsAddTheirChecks) {
  config::Limits l;
  l.g_norm_std_max_mps2 = 1;
  l.g_norm_corrected_std_max_mps2 = 1;
  l.g_norm_corrected_mean_tol_mps2 = 0.05;
  l.offset_abs_max_mps2 = 0.3;
  const auto c = judge(two_segments(0.1, 0.1, 0.01, 0.01), l, 9.8123);
  ASSERT_EQ(c.size(), 9u);
  EXPECT_EQ(c[2].name, "g_norm_corrected_mean_error");
  EXPECT_TRUE(c[2].passed);    // |9.81 - 9.8123| = 0.0023
  EXPECT_FALSE(c[5].passed);   // |9.90 - 9.8123| = 0.0877
  EXPECT_EQ(c[7].name, "offset_abs_y");
  EXPECT_FALSE(c[7].passed);   // 0.4 > 0.3
  EXPECT_TRUE(c[6].passed);
}

TEST(Checks, NanNeverPassesAndNoChecksIsNotAPass) {
  config::Limits l;
  l.g_norm_std_max_mps2 = 1;
  l.g_norm_corrected_std_max_mps2 = 1;
  const auto c = judge(two_segments(std::numeric_limits<double>::quiet_NaN(), 0, 0, 0), l, 9.81);
  EXPECT_FALSE(c[0].passed);
  EXPECT_FALSE(all_passed({}));
}

namespace {
// Two 24-stop sweeps of a part with bias and scale errors; every stop mean has u = 0.02/√100.
std::vector<SegmentResult> swept_part() {
  const Eigen::Vector3d s(1.01, 0.99, 1.005), b(0.3, -0.2, 0.1);
  std::vector<SegmentResult> segs(2);
  for (int k = 0; k < 2; ++k) {
    segs[k].axis = k == 0 ? config::SweepAxis::Z : config::SweepAxis::Y;
    for (int i = 0; i < 24; ++i) {
      // The Y sweep 5° off the Z sweep's angles, so no two stops tie for an axis's eq. 2 offset.
      const double th = (15.0 * i + (k == 0 ? 0 : 5)) * M_PI / 180;
      const Eigen::Vector3d f = k == 0 ? Eigen::Vector3d(std::cos(th), std::sin(th), 0) : Eigen::Vector3d(std::cos(th), 0, std::sin(th));
      StopResult st;
      st.angle_deg = 15.0 * i;
      st.mean_mps2 = s.cwiseProduct(9.8123 * f) + b;
      st.std_mps2 = {0.02, 0.02, 0.02};
      st.samples = 500;
      st.n_eff = 100;
      segs[k].stops.push_back(st);
    }
  }
  return segs;
}
}  // namespace

// A |g| std check's u is the noise of the stop means propagated through the statistic (first
// order), here against finite differences through the whole analysis (offsets included), and far
// below the old s/√(2(n−1)), which took the angle structure of |g| for noise.
TEST(Checks, StdCheckUncertaintyIsTheStopNoisePropagated) {
  config::Limits l;
  l.g_norm_std_max_mps2 = 1;
  l.g_norm_corrected_std_max_mps2 = 1;
  const auto segs = swept_part();
  const auto a = analyse_device(segs, 9.8123, {});
  const auto c = judge(a, l, 9.8123);
  ASSERT_EQ(c.size(), 4u);
  const double u_stop = 0.02 / 10;
  std::array<double, 4> var{};  // Z raw, Z corrected, Y raw, Y corrected
  for (int k = 0; k < 2; ++k)
    for (size_t i = 0; i < 24; ++i)
      for (int ax = 0; ax < 3; ++ax) {
        auto p = segs;
        constexpr double h = 1e-6;
        p[k].stops[i].mean_mps2[ax] += h;
        const auto ap = analyse_device(p, 9.8123, {});
        for (int j = 0; j < 2; ++j) {
          const double d_raw = (ap.segments[j].g_norm.std - a.segments[j].g_norm.std) / h;
          const double d_cor = (ap.segments[j].g_norm_corrected.std - a.segments[j].g_norm_corrected.std) / h;
          var[2 * j] += d_raw * d_raw * u_stop * u_stop;
          var[2 * j + 1] += d_cor * d_cor * u_stop * u_stop;
        }
      }
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(c[j].u, std::sqrt(var[j]), 1e-3 * std::sqrt(var[j])) << c[j].name << " " << c[j].segment;
    EXPECT_LT(c[j].u, 0.25 * c[j].value / std::sqrt(46.0)) << c[j].name << " " << c[j].segment;
  }
}

TEST(Checks, AValueWithinTwoUncertaintiesOfItsLimitIsMarginal) {
  const auto a = analyse_device(swept_part(), 9.8123, {});
  config::Limits l;
  l.g_norm_std_max_mps2 = 1;
  l.g_norm_corrected_std_max_mps2 = 1;
  const auto u = judge(a, l, 9.8123);
  // Z raw: limit 1.5u above the value (a marginal PASS); Z corrected: 1.5u below (a marginal FAIL);
  // Y: 3u away on either side, not marginal.
  l.g_norm_std_max_mps2 = u[0].value + 1.5 * u[0].u;
  l.g_norm_corrected_std_max_mps2 = u[1].value - 1.5 * u[1].u;
  auto c = judge(a, l, 9.8123);
  EXPECT_TRUE(c[0].marginal);
  EXPECT_TRUE(c[0].passed);
  EXPECT_TRUE(c[1].marginal);
  EXPECT_FALSE(c[1].passed);
  l.g_norm_std_max_mps2 = u[2].value + 3 * u[2].u;
  l.g_norm_corrected_std_max_mps2 = u[3].value - 3 * u[3].u;
  c = judge(a, l, 9.8123);
  EXPECT_FALSE(c[2].marginal);
  EXPECT_TRUE(c[2].passed);
  EXPECT_FALSE(c[3].marginal);
  EXPECT_FALSE(c[3].passed);
}

TEST(ParameterChecks, TwoSidedLimitsFromTheSpecTableAndNaNFails) {
  tr::sequencer::Calibration fit;
  fit.fitted = true;
  fit.bias_mps2 = {0.5, -0.7, 0.0};  // y: −71 mg, beyond the MPU-9250's ±60 mg
  fit.bias_u_mps2 = {1e-4, 1e-4, 1e-4};
  fit.scale_factor = {1.0, 1.0, 1.0299};  // z: just inside ±3 %, within 2u of the edge
  fit.scale_u = {1e-5, 1e-5, 1e-4};
  fit.model = tr::config::CalibrationModel::bias_scale;  // no cross terms: no cross_axis_* checks
  tr::sequencer::NoiseEstimate noise;  // not determined: NaN, FAIL
  noise.reason = "the chip's filter bandwidth is not known";
  const tr::sequencer::ParameterEstimates e{&fit, nullptr, &noise};
  const auto checks = tr::sequencer::judge_parameters(e, tr::config::ChipModel::mpu9250, {});
  ASSERT_EQ(checks.size(), 9u);
  auto find = [&](const std::string& n) -> const tr::sequencer::Check& {
    for (const auto& c : checks)
      if (c.name == n) return c;
    throw std::runtime_error(n);
  };
  const auto& by = find("bias_y");
  EXPECT_FALSE(by.passed);
  EXPECT_EQ(by.comparison, "in");
  ASSERT_TRUE(by.range);
  EXPECT_NEAR((*by.range)[0], -60 * 9.80665e-3, 1e-12);
  EXPECT_TRUE(by.segment.empty());
  EXPECT_EQ(by.message, "bias_y = −0.700 m/s² (−71 mg), limit ±60 mg (fit)");
  EXPECT_TRUE(find("bias_x").passed);
  const auto& sz = find("sensitivity_z");
  EXPECT_TRUE(sz.passed);
  EXPECT_TRUE(sz.marginal);  // 1.0299 is 1e-4 from 1.03 with u = 1e-4
  EXPECT_FALSE(find("noise_density_x").passed);
  EXPECT_NE(find("noise_density_x").message.find("not determined: the chip's filter bandwidth is not known"),
            std::string::npos);
  // A recipe's tighter figures win over the datasheet's.
  tr::config::SpecConfig tight;
  tight.mpu9250.bias_tol_mg = std::array<double, 3>{40, 80, 80};
  const auto t = tr::sequencer::judge_parameters(e, tr::config::ChipModel::mpu9250, tight);
  EXPECT_FALSE(t[0].passed);  // bias_x 0.5 m/s² = 51 mg > 40
  EXPECT_TRUE(t[2].passed);   // bias_y −71 mg within ±80
}

namespace {
// A Z-only sweep of `angles` with x and y reading the nominal gravity and a noise std of `std` on
// every axis (0: a noise-free emulation such as i2c-stub), `samples` per stop.
DeviceAnalysis z_sweep(const std::vector<double>& angles, double std, int samples = 500) {
  DeviceAnalysis a;
  a.segments.resize(1);
  a.segments[0].axis = config::SweepAxis::Z;
  for (double ang : angles) {
    StopResult s;
    s.angle_deg = ang;
    s.mean_mps2 = {9.81 * std::cos(ang * M_PI / 180), 9.81 * std::sin(ang * M_PI / 180), 0.1};
    s.std_mps2 = Eigen::Vector3d::Constant(std);
    s.samples = samples;
    a.segments[0].stops.push_back(s);
  }
  return a;
}
const Check& named(const std::vector<Check>& cs, const std::string& n) {
  for (const auto& c : cs)
    if (c.name == n) return c;
  throw std::runtime_error("no check " + n);
}
}  // namespace

// Which axes the schedule swings through gravity decides which stuck_* exist: z along the rotation
// axis of a Z-only sweep never sees gravity change, so nothing could tell it stuck.
TEST(DefectChecks, StuckIsJudgedOnTheAxesTheScheduleSwings) {
  const double lsb = 9.80665 / 16384;
  const auto cs = judge_defects(z_sweep({0, 45, 90}, 40 * lsb), 9.81, lsb);
  EXPECT_NEAR(named(cs, "stuck_x").value, 1.0, 1e-12);  // cos 0 − cos 90: the geometry's g
  EXPECT_NEAR(named(cs, "stuck_y").value, 1.0, 1e-12);
  EXPECT_TRUE(named(cs, "stuck_x").passed);
  EXPECT_THROW(named(cs, "stuck_z"), std::runtime_error);
  EXPECT_EQ(cs.size(), 2u + 3u);
  for (const char* n : {"saturation_x", "saturation_y", "saturation_z"}) EXPECT_TRUE(named(cs, n).passed);
}

// A flat stop amid live ones is clipping; flat everywhere (noise-free data, a dead axis) is not; a
// stop of a few samples cannot be called flat.
TEST(DefectChecks, SaturationCountsFlatStopsOfALiveAxis) {
  const double lsb = 9.80665 / 16384;
  auto a = z_sweep({0, 90, 180, 270}, 40 * lsb);
  a.segments[0].stops[1].std_mps2[1] = 0;  // y flat at 90°
  auto cs = judge_defects(a, 9.81, lsb);
  EXPECT_EQ(named(cs, "saturation_y").value, 1.0);
  EXPECT_FALSE(named(cs, "saturation_y").passed);
  EXPECT_NE(named(cs, "saturation_y").message.find("at Z 90°"), std::string::npos) << named(cs, "saturation_y").message;
  EXPECT_TRUE(named(cs, "saturation_x").passed);
  const auto quiet = judge_defects(z_sweep({0, 90, 180, 270}, 0), 9.81, lsb);
  for (const char* n : {"saturation_x", "saturation_y", "saturation_z", "stuck_x", "stuck_y"})
    EXPECT_TRUE(named(quiet, n).passed) << named(quiet, n).message;
  auto few = z_sweep({0, 90, 180, 270}, 40 * lsb, 5);
  few.segments[0].stops[1].std_mps2[1] = 0;
  EXPECT_TRUE(named(judge_defects(few, 9.81, lsb), "saturation_y").passed);
  EXPECT_EQ(judge_defects(a, 9.81, 0).size(), 2u);  // resolution unknown: saturation left out
}

TEST(ParameterChecks, CrossAxisChecksJudgeTheFittedNonOrthogonality) {
  tr::sequencer::Calibration fit;
  fit.model = tr::config::CalibrationModel::bias_scale_cross;
  fit.fitted = true;
  fit.bias_u_mps2 = {1e-4, 1e-4, 1e-4};
  fit.scale_u = {1e-5, 1e-5, 1e-5};
  fit.cross_axis = {0.0304, -0.0199, 0};  // xy 3.04 % beyond ±2 %; xz −1.99 %, within 2u of the edge
  fit.cross_axis_u = {1e-4, 1e-4, 0};
  tr::sequencer::NoiseEstimate noise;
  const tr::sequencer::ParameterEstimates e{&fit, nullptr, &noise};
  for (auto model : {tr::config::ChipModel::mpu9250, tr::config::ChipModel::lsm9ds1}) {
    const auto checks = tr::sequencer::judge_parameters(e, model, {});
    ASSERT_EQ(checks.size(), 11u);
    EXPECT_EQ(checks[6].name, "cross_axis_xy");
    EXPECT_EQ(checks[7].name, "cross_axis_xz");
    EXPECT_FALSE(checks[6].passed);
    EXPECT_EQ(checks[6].units, "%");
    EXPECT_EQ(checks[6].comparison, "in");
    EXPECT_NEAR(checks[6].value, 3.04, 1e-12);
    EXPECT_NEAR(checks[6].u, 0.01, 1e-12);
    EXPECT_EQ((*checks[6].range)[0], -2);
    EXPECT_EQ(checks[6].message, "cross_axis_xy = +3.04 % (cosine between the x and y sensing axes), limit ±2 % (fit)");
    EXPECT_TRUE(checks[7].passed);
    EXPECT_TRUE(checks[7].marginal);
  }
  // Per-model override; a fit that was not made fails them with its reason.
  tr::config::SpecConfig loose;
  loose.mpu9250.cross_axis_tol_pct = 3.5;
  EXPECT_TRUE(tr::sequencer::judge_parameters(e, tr::config::ChipModel::mpu9250, loose)[6].passed);
  EXPECT_FALSE(tr::sequencer::judge_parameters(e, tr::config::ChipModel::lsm9ds1, loose)[6].passed);
  fit.fitted = false;
  fit.reason = "did not converge in 100 iterations";
  const auto nf = tr::sequencer::judge_parameters(e, tr::config::ChipModel::mpu9250, {});
  EXPECT_FALSE(nf[6].passed);
  EXPECT_EQ(nf[6].message, "cross_axis_xy not determined (fit): did not converge in 100 iterations");
  // One sweep plane: left out with bias and sensitivity.
  EXPECT_EQ(tr::sequencer::judge_parameters(e, tr::config::ChipModel::mpu9250, {}, false).size(), 3u);
}
