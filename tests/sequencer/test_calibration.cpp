// The calibration fit recovers bias and scale that eq. 2 cannot tell apart, and with cross terms
// the non-orthogonality of the x–y and x–z sensing axes.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "sequencer/calibration.hpp"

using namespace tr;
using namespace tr::sequencer;
using config::SweepAxis;

namespace {
constexpr double kG = 9.8123;

std::vector<SegmentResult> sweep(const Eigen::Vector3d& b, const Eigen::Vector3d& s, double noise = 0) {
  std::vector<SegmentResult> segs;
  unsigned k = 1;
  for (auto ax : {SweepAxis::Z, SweepAxis::Y}) {
    SegmentResult seg;
    seg.axis = ax;
    for (int i = 0; i < 24; ++i) {
      const double t = 15.0 * i * std::numbers::pi / 180;
      const Eigen::Vector3d f =
          ax == SweepAxis::Z ? Eigen::Vector3d(std::cos(t), std::sin(t), 0) : Eigen::Vector3d(std::cos(t), 0, std::sin(t));
      StopResult st;
      st.angle_deg = 15.0 * i;
      // deterministic pseudo-noise
      const Eigen::Vector3d n(std::sin(12.9898 * k), std::sin(78.233 * k), std::sin(37.719 * k));
      ++k;
      st.mean_mps2 = s.cwiseProduct(f * kG) + b + noise * n;
      seg.stops.push_back(st);
    }
    segs.push_back(seg);
  }
  return segs;
}
}  // namespace

TEST(Calibration, RecoversBiasAndScaleExactlyWithoutNoise) {
  const Eigen::Vector3d b(0.34, 0.288, 0.275), s(1.02, 0.985, 1.01);
  const auto c = fit_bias_scale(sweep(b, s), kG);
  ASSERT_TRUE(c.fitted) << c.reason;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(c.bias_mps2[k], b[k], 1e-9);
    EXPECT_NEAR(c.scale_factor[k], s[k], 1e-9);
  }
  EXPECT_LT(c.residual_std_mps2, 1e-9);
  EXPECT_NEAR(calibrated_g_norm(c, s.cwiseProduct(Eigen::Vector3d(0.6, 0.8, 0) * kG) + b), kG, 1e-9);
}

TEST(Calibration, UncertaintyReflectsTheNoise) {
  const Eigen::Vector3d b(0.1, -0.2, 0.05), s(1.0, 1.0, 1.0);
  const auto c = fit_bias_scale(sweep(b, s, 0.002), kG);
  ASSERT_TRUE(c.fitted);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(c.bias_mps2[k], b[k], 5 * c.bias_u_mps2[k] + 1e-6);
    EXPECT_GT(c.bias_u_mps2[k], 0);
    EXPECT_LT(c.bias_u_mps2[k], 0.002);
  }
  EXPECT_GT(c.residual_std_mps2, 0.0005);
  EXPECT_LT(c.residual_std_mps2, 0.004);
}

TEST(Calibration, OnePlaneIsNotEnough) {
  auto segs = sweep({0, 0, 0}, {1, 1, 1});
  segs.pop_back();
  const auto c = fit_bias_scale(segs, kG);
  EXPECT_FALSE(c.fitted);
  EXPECT_NE(c.reason.find("Z and a Y sweep"), std::string::npos);
}

TEST(Calibration, TooFewStopsInAPlaneAreNotACalibration) {
  // The Z sweep at 0/90/180 only: y is seen from one side (+g at 90 deg) at a single stop.
  auto segs = sweep({0.34, 0.288, 0.275}, {1, 1, 1}, 0.002);
  {
    auto& s = segs[0];
    std::vector<StopResult> keep;
    for (const auto& st : s.stops)
      if (st.angle_deg == 0 || st.angle_deg == 90 || st.angle_deg == 180) keep.push_back(st);
    s.stops = keep;
  }
  const auto c = fit_bias_scale(segs, kG);
  EXPECT_FALSE(c.fitted) << "u(b) " << c.bias_u_mps2.transpose() << " u(s) " << c.scale_u.transpose();
  // Either the fit wanders (no convergence) or it lands with uncertainties too large to use.
  EXPECT_TRUE(c.reason.find("poorly determined") != std::string::npos || c.reason.find("did not converge") != std::string::npos)
      << c.reason;
}

TEST(Calibration, PairsGiveBiasAndScaleFromThePlusAndMinusStops) {
  const Eigen::Vector3d b(0.5, -0.3, 0.7), s(1.02, 0.97, 1.01);
  const auto p = pair_bias_scale(sweep(b, s), kG);
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(p[k].determined) << p[k].reason;
    EXPECT_NEAR(p[k].bias_mps2, b[k], 1e-12);
    EXPECT_NEAR(p[k].scale_factor, s[k], 1e-12);
  }
  EXPECT_DOUBLE_EQ(p[0].plus_angle_deg, 0);
  EXPECT_DOUBLE_EQ(p[0].minus_angle_deg, 180);
}

TEST(Calibration, PairsOfAnAxisThatNeverPointsDownAreUndetermined) {
  auto segs = sweep({0, 0, 0}, {1, 1, 1});
  segs.pop_back();  // Z sweep only: z never sees gravity
  const auto p = pair_bias_scale(segs, kG);
  EXPECT_TRUE(p[0].determined);
  EXPECT_FALSE(p[2].determined);
  EXPECT_NE(p[2].reason.find("no stop put the axis along"), std::string::npos) << p[2].reason;
}

TEST(Calibration, NoiseDensityIsTheStopSpreadOverTheFirstOrderNoiseBandwidth) {
  auto segs = sweep({0, 0, 0}, {1, 1, 1});
  const double bw = 44.8, nd_ug = 300;
  const double sigma = nd_ug * 9.80665e-6 * std::sqrt(std::numbers::pi / 2 * bw);
  for (auto& seg : segs)
    for (auto& st : seg.stops) {
      st.samples = 500;
      st.std_mps2 = Eigen::Vector3d::Constant(sigma);
    }
  const auto n = noise_density(segs, bw);
  ASSERT_TRUE(n.determined) << n.reason;
  EXPECT_NEAR(n.enbw_hz, std::numbers::pi / 2 * bw, 1e-12);
  EXPECT_NEAR(n.density_ug_rthz.x(), nd_ug, 1e-9);
  EXPECT_NEAR(n.density_u_ug_rthz.x(), 0, 1e-9);
  EXPECT_EQ(n.stops, 48);
  EXPECT_FALSE(noise_density(segs, 0).determined);
}

// ---- The eight-parameter model: bias, scale and the x–y, x–z non-orthogonality ----

namespace {

// I + C from C_ij in % (order xy, xz, yx, yz, zx, zy), as the sim's error model builds it.
Eigen::Matrix3d one_plus_c(const std::array<double, 6>& c) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(0, 1) = c[0] / 100, m(0, 2) = c[1] / 100, m(1, 0) = c[2] / 100;
  m(1, 2) = c[3] / 100, m(2, 0) = c[4] / 100, m(2, 1) = c[5] / 100;
  return m;
}

// Stops of a Z and a Y sweep read through m = A·f + b (+ Gaussian-ish noise from a seeded LCG).
std::vector<SegmentResult> sweep_a(const Eigen::Matrix3d& a, const Eigen::Vector3d& b, double noise = 0,
                                   uint64_t seed = 1, std::vector<SweepAxis> axes = {SweepAxis::Z, SweepAxis::Y}) {
  std::vector<SegmentResult> segs;
  uint64_t x = seed * 6364136223846793005ull + 1442695040888963407ull;
  auto gauss = [&x] {
    double s = 0;  // Irwin–Hall: 12 uniforms − 6, σ = 1
    for (int i = 0; i < 12; ++i) {
      x = x * 6364136223846793005ull + 1442695040888963407ull;
      s += static_cast<double>(x >> 11) / 9007199254740992.0;
    }
    return s - 6;
  };
  for (auto ax : axes) {
    SegmentResult seg;
    seg.axis = ax;
    const config::SweepPlane plane = config::sweep_plane(ax);
    for (int i = 0; i < 24; ++i) {
      const double t = 15.0 * i * std::numbers::pi / 180;
      Eigen::Vector3d f = Eigen::Vector3d::Zero();
      f[plane.first] = std::cos(t);
      f[plane.second] = std::sin(t);
      StopResult st;
      st.angle_deg = 15.0 * i;
      st.mean_mps2 = a * f * kG + b;
      for (int k = 0; k < 3; ++k) st.mean_mps2[k] += noise * gauss();
      seg.stops.push_back(st);
    }
    segs.push_back(seg);
  }
  return segs;
}

// The true non-orthogonality (cosine between sensing directions i and j) and row lengths of A.
double cosine(const Eigen::Matrix3d& a, int i, int j) { return a.row(i).dot(a.row(j)) / (a.row(i).norm() * a.row(j).norm()); }

}  // namespace

TEST(CalibrationCross, RecoversNonOrthogonalityBiasAndScaleExactlyWithoutNoise) {
  const Eigen::Vector3d b(0.34, 0.288, 0.275), s(1.02, 0.985, 1.01);
  // x–y and x–z terms, and a y–z term the schedule cannot see.
  const Eigen::Matrix3d a = s.asDiagonal() * one_plus_c({1.5, -0.8, 1.2, 0.0, -0.6, 0.0});
  const auto c = fit_calibration(sweep_a(a, b), kG, config::CalibrationModel::bias_scale_cross);
  ASSERT_TRUE(c.fitted) << c.reason;
  EXPECT_EQ(c.model, config::CalibrationModel::bias_scale_cross);
  // Exact up to the second-order shift from holding K_yz = 0 (here cos_yz = C_yx·C_zx = −7e-5).
  EXPECT_NEAR(c.cross_axis[0], cosine(a, 0, 1), 2e-6);  // ≈ C_xy + C_yx = 2.7 %
  EXPECT_NEAR(c.cross_axis[1], cosine(a, 0, 2), 2e-6);  // ≈ C_xz + C_zx = −1.4 %
  EXPECT_NEAR(c.cross_axis[0], 0.027, 5e-4);
  EXPECT_NEAR(c.cross_axis[1], -0.014, 5e-4);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(c.bias_mps2[k], b[k], 1e-9);
    EXPECT_NEAR(c.scale_factor[k], a.row(k).norm(), 2e-8);  // the sensing direction's length
  }
  EXPECT_LT(c.residual_std_mps2, 1e-9);
  // The one map from a raw mean to the calibrated force gives |f| = g for any f in the swept planes.
  const Eigen::Vector3d f = Eigen::Vector3d(0.6, 0.8, 0) * kG;
  EXPECT_NEAR(calibrated_g_norm(c, a * f + b), kG, 1e-9);
  EXPECT_NEAR(calibrated_force(c, a * f + b).norm(), kG, 1e-9);
}

TEST(CalibrationCross, TheYZTermIsNotObservableAndChangesTheOthersOnlyAtSecondOrder) {
  const Eigen::Vector3d b(0.1, -0.2, 0.05), s(1, 1, 1);
  const Eigen::Matrix3d a = one_plus_c({1.0, 1.0, 0, 2.0, 0, 2.0});  // y–z non-orthogonality 4 %
  const auto c = fit_calibration(sweep_a(a, b), kG, config::CalibrationModel::bias_scale_cross);
  ASSERT_TRUE(c.fitted) << c.reason;
  EXPECT_LT(c.residual_std_mps2, 1e-9);  // fits exactly: |g| cannot tell the y–z term
  // Second order: shifted by ≈ K_yz·K_xz = 4 % · 1 % = 4e-4, against first-order terms of 1e-2.
  EXPECT_NEAR(c.cross_axis[0], cosine(a, 0, 1), 6e-4);
  EXPECT_NEAR(c.cross_axis[1], cosine(a, 0, 2), 6e-4);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.bias_mps2[k], b[k], 1e-9);
  const auto nine = fit_calibration(sweep_a(a, b), kG, config::CalibrationModel::bias_scale_cross_yz);
  EXPECT_FALSE(nine.fitted);
  EXPECT_NE(nine.reason.find("not observable"), std::string::npos) << nine.reason;
}

TEST(CalibrationCross, SixParameterFitCannotAbsorbCrossTermsTheEightParameterFitDoes) {
  // The audit: ±2 % cross terms with exact scale raise the six-parameter residual many times over.
  const Eigen::Vector3d b(0.2, -0.1, 0.3);
  const Eigen::Matrix3d a = one_plus_c({2, -2, 2, 0, -2, 0});
  const double noise = 0.002;
  const auto six = fit_calibration(sweep_a(a, b, noise, 7), kG, config::CalibrationModel::bias_scale);
  const auto eight = fit_calibration(sweep_a(a, b, noise, 7), kG, config::CalibrationModel::bias_scale_cross);
  ASSERT_TRUE(eight.fitted) << eight.reason;
  EXPECT_GT(six.residual_std_mps2, 20 * eight.residual_std_mps2);
  EXPECT_NEAR(eight.residual_std_mps2, noise, 0.5 * noise);
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(eight.cross_axis_u[k], 0);
    EXPECT_NEAR(eight.cross_axis[k], cosine(a, 0, k + 1), 3 * eight.cross_axis_u[k]);
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(eight.bias_mps2[k], b[k], 3 * eight.bias_u_mps2[k]);
    EXPECT_NEAR(eight.scale_factor[k], a.row(k).norm(), 3 * eight.scale_u[k]);
  }
}

TEST(CalibrationCross, CoverageOfTwoUOverFiftySeeds) {
  // The covariance's u means what it says: the true non-orthogonality lies within 2u of the fitted
  // one in ≈ 95 % of noisy fits (≥ 85 % demanded over 60 seeds × 2 terms).
  int inside = 0, total = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    const double c1 = 0.018 * std::sin(1.3 * double(seed)), c2 = -0.018 * std::cos(0.7 * double(seed));
    const Eigen::Matrix3d a = Eigen::Vector3d(1.01, 0.99, 1.0).asDiagonal() *
                              one_plus_c({100 * c1, 100 * c2, 100 * c1 / 2, 0, -100 * c2 / 3, 0});
    const auto c = fit_calibration(sweep_a(a, {0.1, 0.2, -0.3}, 0.003, seed), kG,
                                   config::CalibrationModel::bias_scale_cross);
    ASSERT_TRUE(c.fitted) << c.reason;
    for (int k = 0; k < 2; ++k) {
      ++total;
      inside += std::abs(c.cross_axis[k] - cosine(a, 0, k + 1)) <= 2 * c.cross_axis_u[k];
    }
  }
  EXPECT_GE(inside, 0.85 * total) << inside << " of " << total;
  std::printf("unit cross-axis 2u coverage: %d of %d\n", inside, total);
}

TEST(CalibrationCross, NeedsStopsOffTheAxes) {
  // Stops at multiples of 90° only: f_x·f_y = f_x·f_z = 0 at every stop, so neither term is seen.
  auto segs = sweep_a(Eigen::Matrix3d::Identity(), {0, 0, 0}, 0.002);
  for (auto& seg : segs) {
    std::vector<StopResult> keep;
    for (const auto& st : seg.stops)
      if (std::fmod(st.angle_deg, 90.0) == 0) keep.push_back(st);
    seg.stops = keep;
  }
  segs[0].stops.push_back(segs[0].stops[0]);  // 10 stops, enough for 8 parameters by count
  segs[1].stops.push_back(segs[1].stops[1]);
  const auto c = fit_calibration(segs, kG, config::CalibrationModel::bias_scale_cross);
  EXPECT_FALSE(c.fitted);
}

// The X sweep (gravity in the y–z plane) makes the y–z term observable: the nine-parameter fit
// recovers all three cosines, and the row lengths as scale, exactly on noise-free stop means.
TEST(CalibrationNine, RecoversAllThreeCosinesExactlyWithAnXSweep) {
  const Eigen::Vector3d b(0.34, 0.288, 0.275), s(1.02, 0.985, 1.01);
  const Eigen::Matrix3d a = s.asDiagonal() * one_plus_c({1.5, -0.8, 1.2, 2.0, -0.6, 1.1});
  const std::vector<SweepAxis> zyx{SweepAxis::Z, SweepAxis::Y, SweepAxis::X};
  const auto c = fit_calibration(sweep_a(a, b, 0, 1, zyx), kG, config::CalibrationModel::bias_scale_cross_yz);
  ASSERT_TRUE(c.fitted) << c.reason;
  EXPECT_EQ(c.model, config::CalibrationModel::bias_scale_cross_yz);
  EXPECT_TRUE(c.unobservable.empty());
  EXPECT_NEAR(c.cross_axis[0], cosine(a, 0, 1), 1e-9);
  EXPECT_NEAR(c.cross_axis[1], cosine(a, 0, 2), 1e-9);
  EXPECT_NEAR(c.cross_axis[2], cosine(a, 1, 2), 1e-9);  // ≈ C_yz + C_zy = 3.1 %
  EXPECT_NEAR(c.cross_axis[2], 0.031, 5e-4);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(c.bias_mps2[k], b[k], 1e-9);
    EXPECT_NEAR(c.scale_factor[k], a.row(k).norm(), 1e-9);
  }
  EXPECT_LT(c.residual_std_mps2, 1e-9);
  // Every direction now, not only the swept planes: |calibrated f| = g anywhere on the sphere.
  const Eigen::Vector3d f = Eigen::Vector3d(0.48, 0.6, 0.64) * kG;
  EXPECT_NEAR(calibrated_g_norm(c, a * f + b), kG, 1e-9);
  // Without the X sweep the same part's y–z term is refused and named unobservable.
  const auto zy = fit_calibration(sweep_a(a, b), kG, config::CalibrationModel::bias_scale_cross_yz);
  EXPECT_FALSE(zy.fitted);
  EXPECT_NE(zy.reason.find("X sweep"), std::string::npos) << zy.reason;
  EXPECT_EQ(zy.unobservable, (std::vector<std::string>{"cross_axis_yz"}));
}

TEST(CalibrationNine, NoisyNineParameterFitCoversTheTruth) {
  const Eigen::Matrix3d a = Eigen::Vector3d(1.01, 0.99, 1.0).asDiagonal() * one_plus_c({2, -2, 2, -2, 2, 2});
  const std::vector<SweepAxis> zyx{SweepAxis::Z, SweepAxis::Y, SweepAxis::X};
  const auto c = fit_calibration(sweep_a(a, {0.1, 0.2, -0.3}, 0.002, 3, zyx), kG,
                                 config::CalibrationModel::bias_scale_cross_yz);
  ASSERT_TRUE(c.fitted) << c.reason;
  const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(c.cross_axis_u[k], 0);
    EXPECT_NEAR(c.cross_axis[k], cosine(a, pairs[k][0], pairs[k][1]), 4 * c.cross_axis_u[k]);
    EXPECT_NEAR(c.scale_factor[k], a.row(k).norm(), 4 * c.scale_u[k]);
  }
}

// "auto": the simplest observable model the F-test of the next larger one does not beat.
TEST(CalibrationChoice, OrthogonalAxesGiveTheSixParameterModel) {
  const Eigen::Matrix3d a = Eigen::Vector3d(1.01, 0.99, 1.0).asDiagonal() * Eigen::Matrix3d::Identity();
  const std::vector<SweepAxis> zyx{SweepAxis::Z, SweepAxis::Y, SweepAxis::X};
  int six = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const auto c = fit_calibration(sweep_a(a, {0.1, 0.2, -0.3}, 0.002, seed, zyx), kG, config::CalibrationModel::automatic);
    ASSERT_TRUE(c.fitted) << c.reason;
    EXPECT_EQ(c.choice.requested, config::CalibrationModel::automatic);
    ASSERT_EQ(c.choice.candidates.size(), 3u);
    EXPECT_FALSE(c.choice.candidates[0].f);  // the simplest is compared with nothing
    ASSERT_TRUE(c.choice.candidates[1].p_value);
    six += c.model == config::CalibrationModel::bias_scale;
    if (c.model == config::CalibrationModel::bias_scale) {
      EXPECT_NE(c.choice.reason.find("no more than noise would"), std::string::npos) << c.choice.reason;
    }
    // White noise, no model error: χ²/dof ≈ 1 for each candidate (here V is unknown: 0).
  }
  EXPECT_GE(six, 18);  // a 1 % test twice per fit: ≈ 2 % of fits take a larger model by chance
}

TEST(CalibrationChoice, CrossTermsGiveTheModelThatObservesThem) {
  const Eigen::Matrix3d a = one_plus_c({2, -2, 2, -2, 2, -1});  // y–z cosine ≈ −3 %
  // Z and Y: the eight-parameter model, the y–z term named unobservable.
  auto c = fit_calibration(sweep_a(a, {0.1, 0.2, -0.3}, 0.002, 5), kG, config::CalibrationModel::automatic);
  ASSERT_TRUE(c.fitted) << c.reason;
  EXPECT_EQ(c.model, config::CalibrationModel::bias_scale_cross);
  EXPECT_EQ(c.choice.candidates.size(), 2u);
  EXPECT_EQ(c.unobservable, (std::vector<std::string>{"cross_axis_yz"}));
  EXPECT_NE(c.choice.reason.find("bias+scale+cross: its 2 more terms"), std::string::npos) << c.choice.reason;
  // With the X sweep: nine.
  c = fit_calibration(sweep_a(a, {0.1, 0.2, -0.3}, 0.002, 5, {SweepAxis::Z, SweepAxis::Y, SweepAxis::X}), kG,
                      config::CalibrationModel::automatic);
  ASSERT_TRUE(c.fitted) << c.reason;
  EXPECT_EQ(c.model, config::CalibrationModel::bias_scale_cross_yz);
  EXPECT_TRUE(c.unobservable.empty());
  // A y–z term alone (x–y, x–z zero): eight is not beaten over six, nine is, against six.
  const Eigen::Matrix3d ayz = one_plus_c({0, 0, 0, 2, 0, 1});
  c = fit_calibration(sweep_a(ayz, {0.1, 0.2, -0.3}, 0.002, 5, {SweepAxis::Z, SweepAxis::Y, SweepAxis::X}), kG,
                      config::CalibrationModel::automatic);
  ASSERT_TRUE(c.fitted) << c.reason;
  EXPECT_EQ(c.model, config::CalibrationModel::bias_scale_cross_yz);
  EXPECT_NE(c.choice.reason.find("over bias+scale "), std::string::npos) << c.choice.reason;
}

TEST(CalibrationChoice, FDistributionTail) {
  // Table values: F(2, 40) 5 % point 3.232, 1 % point 5.179; F(1, 10) 5 % point 4.965.
  EXPECT_NEAR(f_distribution_upper_tail(3.232, 2, 40), 0.05, 2e-4);
  EXPECT_NEAR(f_distribution_upper_tail(5.179, 2, 40), 0.01, 1e-4);
  EXPECT_NEAR(f_distribution_upper_tail(4.965, 1, 10), 0.05, 2e-4);
  EXPECT_DOUBLE_EQ(f_distribution_upper_tail(0, 2, 40), 1.0);
  EXPECT_LT(f_distribution_upper_tail(1e4, 2, 40), 1e-12);
}
