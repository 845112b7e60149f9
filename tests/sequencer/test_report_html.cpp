#include <string>

#include <gtest/gtest.h>

#include "sequencer/report_html.hpp"

using namespace tr;
using namespace tr::sequencer;

namespace {

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

RunRecord hostile_record() {
  RunRecord r;
  r.recipe_name = "eol</title><script>alert(1)</script>";
  r.gravity.value_mps2 = 9.80665;
  r.outcome = Outcome::fail;
  DeviceRecord d;
  d.spec = {"dut<img src=x onerror=alert(2)>", config::ChipModel::mpu9250, "i2c-1", 0x68};
  d.identity = {"<script>alert(3)</script>", "A'1\"", 1, 1};
  d.outcome = Outcome::fail;
  d.analysed = true;
  SegmentResult seg;
  seg.axis = config::SweepAxis::Z;
  for (const double a : {0.0, 90.0, 180.0, 270.0}) {
    StopResult st;
    st.angle_deg = a;
    st.g_norm_mps2 = 9.8 + a / 1e4;
    st.g_norm_corrected_mps2 = 9.806 + a / 1e6;
    seg.stops.push_back(st);
  }
  d.analysis.segments = {seg};
  Check fail;
  fail.name = "g_norm_std";
  fail.segment = "Z";
  fail.value = 0.5;
  fail.limit = 0.37;
  fail.u = 0.01;
  fail.message = "g_norm_std = 0.5 <script>alert(4)</script>";
  Check pass = fail;
  pass.name = "g_norm_corrected_std";
  pass.value = 0.01;
  pass.passed = true;
  pass.message = "fine";
  d.checks = {pass, fail};
  r.devices = {d};
  return r;
}

}  // namespace

TEST(ReportHtml, NothingFromInputBecomesMarkup) {
  const std::string h = report_html(hostile_record());
  EXPECT_EQ(h.find("<script"), std::string::npos) << "no script at all: the page has none of its own";
  EXPECT_EQ(h.find("<img"), std::string::npos);
  EXPECT_NE(h.find("&lt;script&gt;alert(3)&lt;/script&gt;"), std::string::npos);  // the serial, shown as text
  EXPECT_NE(h.find("&lt;script&gt;alert(4)&lt;/script&gt;"), std::string::npos);  // the message
  EXPECT_NE(h.find("dut&lt;img src=x onerror=alert(2)&gt;"), std::string::npos);
  EXPECT_EQ(h.find("A'1\""), std::string::npos);
  EXPECT_NE(h.find("A&#39;1&quot;"), std::string::npos);
}

TEST(ReportHtml, FailedChecksComeFirstThenAllChecks) {
  const std::string h = report_html(hostile_record());
  const size_t failed = h.find("<table class=\"checks failed-checks\">");
  const size_t all = h.find("<table class=\"checks all-checks\">");
  ASSERT_NE(failed, std::string::npos);
  ASSERT_NE(all, std::string::npos);
  EXPECT_LT(failed, all);
  // The failed table holds the failure only; all checks hold both.
  const std::string failed_table = h.substr(failed, h.find("</table>", failed) - failed);
  EXPECT_EQ(count(failed_table, "<tr class=\"check"), 1u);
  EXPECT_NE(failed_table.find("data-check=\"g_norm_std\""), std::string::npos);
  EXPECT_NE(failed_table.find("&lt;= 0.37"), std::string::npos);  // the limit, its comparison escaped
  const std::string all_table = h.substr(all, h.find("</table>", all) - all);
  EXPECT_EQ(count(all_table, "<tr class=\"check"), 2u);
}

TEST(ReportHtml, TheGNormPlotHoldsEveryStopOfBothSeriesAndTheBand) {
  const std::string h = report_html(hostile_record());
  EXPECT_EQ(count(h, "data-plot=\"g-norm\""), 1u);
  EXPECT_EQ(count(h, "data-series=\"raw (eq. 1)\" data-angle="), 4u);
  EXPECT_EQ(count(h, "data-plot=\"g-norm-corrected\""), 1u);
  EXPECT_EQ(count(h, "data-series=\"eq. 3 offsets\" data-angle="), 8u);  // in both |g| plots
  EXPECT_NE(h.find("data-series=\"raw (eq. 1)\" data-angle=\"0\" data-g=\"9.8\""), std::string::npos);
  // No fit: no calibrated series, and the axis-means plot draws the ideal part's curve.
  EXPECT_EQ(h.find("calibrated ("), std::string::npos);
  EXPECT_NE(h.find("data-series=\"ideal x\""), std::string::npos);
  // The band is the corrected-std limit around g_local, as the check states it.
  EXPECT_NE(h.find("class=\"band\" data-level=\"±corrected std limit 0.37\" data-y=\"9.80665\" data-half-width=\"0.37\""),
            std::string::npos);
  EXPECT_NE(h.find("<a class=\"socket fail\" href=\"#dut-1\""), std::string::npos);
}
