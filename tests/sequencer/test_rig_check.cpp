// The rig self-check as a pure function of the DUTs' stop means.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "sequencer/rig_check.hpp"

using namespace tr;
using namespace tr::sequencer;

namespace {

constexpr double kG = 9.8123;

// A DUT whose readings are m = s·f + b for the TRUE table angle (commanded + table_error(stop)),
// mounted `mount_deg` off about the sweep axis; its fit knows b and s.
DeviceRecord dut(const Eigen::Vector3d& s, const Eigen::Vector3d& b, double mount_deg,
                 const std::function<double(size_t seg, size_t i)>& table_error_deg, bool fitted = true) {
  DeviceRecord d;
  d.analysed = true;
  d.outcome = Outcome::pass;
  for (size_t seg = 0; seg < 2; ++seg) {
    SegmentResult r;
    r.axis = seg == 0 ? config::SweepAxis::Z : config::SweepAxis::Y;
    for (size_t i = 0; i < 24; ++i) {
      const double cmd = 15.0 * double(i);
      const double th = (cmd + table_error_deg(seg, i) + mount_deg) * std::numbers::pi / 180;
      Eigen::Vector3d f = seg == 0 ? Eigen::Vector3d(std::cos(th), std::sin(th), 0) : Eigen::Vector3d(std::cos(th), 0, std::sin(th));
      StopResult st;
      st.angle_deg = cmd;
      st.mean_mps2 = s.cwiseProduct(kG * f) + b;
      st.samples = 500;
      r.stops.push_back(st);
    }
    d.analysis.segments.push_back(r);
  }
  d.analysis.offsets_mps2 = b + (s - Eigen::Vector3d::Ones()) * kG;  // eq. 2: scale folded in
  CalibrationRecord c;
  c.fit.fitted = fitted;
  c.fit.bias_mps2 = b;
  c.fit.scale_factor = s;
  d.calibration = c;
  return d;
}

}  // namespace

TEST(RigCheckFn, ScaleErrorsOfTheDutsFakeNoTableError) {
  const auto none = [](size_t, size_t) { return 0.0; };
  std::vector<DeviceRecord> ds;
  for (int i = 0; i < 4; ++i)
    ds.push_back(dut({1.03, 0.97, 1.03}, {0.3, -0.2, 0.5}, 0.3 * (i - 1.5), none));
  const auto rc = check_table_angles(ds);
  ASSERT_TRUE(rc);
  EXPECT_LT(rc->max_abs_error_deg, 1e-9);
  EXPECT_TRUE(rc->passed);
  // Without a fit only the eq. 2 offsets can be removed: the scale error shows (≈ 1.7 deg).
  for (auto& d : ds) d.calibration->fit.fitted = false;
  EXPECT_GT(check_table_angles(ds)->max_abs_error_deg, 1.0);
}

TEST(RigCheckFn, ADriftIsMeasuredInFullAgainstTheHomedPosition) {
  // The table lags by 0.075 deg per stop from home (1.725 deg at the last stop of each sweep).
  const auto drift = [](size_t, size_t i) { return -0.075 * double(i); };
  std::vector<DeviceRecord> ds;
  for (int i = 0; i < 3; ++i) ds.push_back(dut({1.01, 0.99, 1.0}, {0.1, 0.1, -0.1}, 0.2 * i, drift));
  const auto rc = check_table_angles(ds);
  ASSERT_TRUE(rc);
  EXPECT_NEAR(rc->max_abs_error_deg, 1.725, 1e-6);  // the mean over stops would have left ≈ 0.86
  EXPECT_FALSE(rc->passed);
  EXPECT_EQ(rc->worst_angle_deg, 345.0);
  for (const auto& s : rc->stops) EXPECT_NEAR(s.error_deg, -0.075 * s.angle_deg / 15.0, 1e-6);
  EXPECT_NE(rc->detail.find("table angle error 1.73 deg at Z 345 deg, limit 1.00 deg"), std::string::npos) << rc->detail;
}

TEST(RigCheckFn, OneLooseStopAnywhereIsCaught) {
  // 1.2 deg off at a single stop in the middle of the Y sweep, right elsewhere.
  const auto bump = [](size_t seg, size_t i) { return seg == 1 && i == 13 ? 1.2 : 0.0; };
  std::vector<DeviceRecord> ds;
  for (int i = 0; i < 5; ++i) ds.push_back(dut({0.98, 1.02, 1.01}, {0, 0.2, 0.4}, -0.1 * i, bump));
  const auto rc = check_table_angles(ds);
  ASSERT_TRUE(rc);
  EXPECT_FALSE(rc->passed);
  EXPECT_NEAR(rc->max_abs_error_deg, 1.2, 1e-6);
  EXPECT_EQ(rc->worst_segment, config::SweepAxis::Y);
  EXPECT_EQ(rc->worst_angle_deg, 195.0);
  // Off at the reference stop itself: every other stop of that sweep then shows it.
  const auto first = [](size_t seg, size_t i) { return seg == 0 && i == 0 ? 1.2 : 0.0; };
  std::vector<DeviceRecord> ds2;
  for (int i = 0; i < 5; ++i) ds2.push_back(dut({0.98, 1.02, 1.01}, {0, 0.2, 0.4}, -0.1 * i, first));
  const auto rc2 = check_table_angles(ds2);
  EXPECT_FALSE(rc2->passed);
  EXPECT_NEAR(rc2->max_abs_error_deg, 1.2, 1e-6);
}

// A bad part on the fixture (here: an axis stuck, so its readings say nothing about the angle and its
// fit leaves a large residual) is judged on its own checks; it must not outvote the good DUTs on the
// table. Three of five such DUTs would move the median by degrees if they voted.
TEST(RigCheckFn, DutsWhoseFitLeavesALargeResidualDoNotVote) {
  const auto none = [](size_t, size_t) { return 0.0; };
  std::vector<DeviceRecord> ds;
  for (int i = 0; i < 2; ++i) ds.push_back(dut({1.01, 0.99, 1.0}, {0.1, 0.0, -0.1}, 0.2 * i, none));
  for (int i = 0; i < 3; ++i) {
    auto bad = dut({1, 1, 1}, {0, 0, 0}, 0, none);
    for (auto& seg : bad.analysis.segments)
      for (auto& st : seg.stops) st.mean_mps2[0] = 4.0;  // x stuck: atan2 then reads nonsense
    bad.calibration->fit.residual_std_mps2 = 2.5;
    bad.outcome = Outcome::fail;
    ds.push_back(bad);
  }
  auto rc = check_table_angles(ds);
  ASSERT_TRUE(rc);
  EXPECT_LT(rc->max_abs_error_deg, 1e-9);
  EXPECT_TRUE(rc->passed);
  EXPECT_EQ(rc->stops.front().duts, 2u);
  // The same DUTs counted as trusted would fake a table error far beyond the 1° limit.
  for (auto& d : ds) d.calibration->fit.residual_std_mps2 = 0;
  rc = check_table_angles(ds);
  ASSERT_TRUE(rc);
  EXPECT_GT(rc->max_abs_error_deg, 5.0);
  EXPECT_FALSE(rc->passed);
}
