#include <cmath>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "html/escape.hpp"
#include "html/svg_plot.hpp"

using namespace tr::html;

TEST(HtmlEscape, TheFiveSpecialCharactersBecomeReferences) {
  EXPECT_EQ(escape("<script>alert('x&y')</script> \"q\""),
            "&lt;script&gt;alert(&#39;x&amp;y&#39;)&lt;/script&gt; &quot;q&quot;");
  EXPECT_EQ(escape("SN-0001 µg/√Hz"), "SN-0001 µg/√Hz");  // UTF-8 passes unchanged
  EXPECT_EQ(escape(""), "");
}

TEST(SvgPlot, ExactNumberReadsBackAsTheSameDouble) {
  for (const double v : {9.80665, 0.1 + 0.2, 1e-5, -3.0, 123456.789012345678, 9.806650000000001})
    EXPECT_EQ(std::stod(exact_number(v)), v) << exact_number(v);
  EXPECT_EQ(exact_number(9.80665), "9.80665");
  EXPECT_EQ(exact_number(std::nan("")), "nan");
}

TEST(SvgPlot, NiceTicksAreRoundAndCoverTheRange) {
  EXPECT_EQ(nice_ticks(0, 360, 8), (std::vector<double>{0, 50, 100, 150, 200, 250, 300, 350}));
  const auto t = nice_ticks(9.79, 9.83, 5);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_NEAR(t.front(), 9.79, 1e-12);
  EXPECT_NEAR(t[1] - t[0], 0.01, 1e-12);
  EXPECT_TRUE(nice_ticks(1, 1, 5).empty());
}

TEST(SvgPlot, EveryPointIsAMarkerWithItsValuesAndTheTextIsEscaped) {
  Plot p;
  p.id = "g-norm";
  p.title = "dut<1> |g|";
  p.x_label = "angle";
  p.y_label = "|g|";
  p.attributes = {{"dut", "\"><script>x</script>"}};
  p.levels = {{"g_local", "#000", 9.80665, 0}, {"band", "#0f0", 9.80665, 0.37}};
  p.series = {{"raw", "#f00", {{0, 9.7}, {15, 9.9}, {30, 9.81}}, true, true, false, "angle", "g"},
              {"model", "#00f", {{0, 1}, {30, 2}}, false, true, true, "angle", "g"}};
  const std::string s = svg(p);
  EXPECT_EQ(s.rfind("<svg class=\"plot\"", 0), 0u);
  EXPECT_NE(s.find("viewBox=\"0 0 640.00 320.00\""), std::string::npos);
  EXPECT_EQ(s.find("<script>"), std::string::npos) << s;
  EXPECT_NE(s.find("data-dut=\"&quot;&gt;&lt;script&gt;x&lt;/script&gt;\""), std::string::npos);
  EXPECT_NE(s.find("dut&lt;1&gt; |g|"), std::string::npos);
  const std::regex marker("<circle class=\"pt\" data-series=\"([^\"]*)\" data-angle=\"([^\"]*)\" data-g=\"([^\"]*)\"");
  std::vector<std::string> seen;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), marker); it != std::sregex_iterator(); ++it)
    seen.push_back((*it)[1].str() + "@" + (*it)[2].str() + "=" + (*it)[3].str());
  EXPECT_EQ(seen, (std::vector<std::string>{"raw@0=9.7", "raw@15=9.9", "raw@30=9.81"}));  // the model has no markers
  EXPECT_NE(s.find("<polyline class=\"series-line\" data-series=\"model\""), std::string::npos);
  EXPECT_NE(s.find("stroke-dasharray=\"5 3\""), std::string::npos);
  EXPECT_NE(s.find("<rect class=\"band\" data-level=\"band\" data-y=\"9.80665\" data-half-width=\"0.37\""),
            std::string::npos);
  EXPECT_NE(s.find("<line class=\"level\" data-level=\"g_local\" data-y=\"9.80665\""), std::string::npos);
}

TEST(SvgPlot, PointsLieWhereTheirValuesAreOnTheAxes) {
  Plot p;
  p.x_range = {{0, 100}};
  p.y_range = {{0, 10}};
  p.series = {{"s", "#000", {{0, 0}, {100, 10}, {50, 5}}, true, false, false, "x", "y"}};
  const std::string s = svg(p);
  // Plot area: x 74 … 640 − 16, y 30 … 320 − 76.
  EXPECT_NE(s.find("data-x=\"0\" data-y=\"0\" cx=\"74.00\" cy=\"244.00\""), std::string::npos) << s;
  EXPECT_NE(s.find("data-x=\"100\" data-y=\"10\" cx=\"624.00\" cy=\"30.00\""), std::string::npos);
  EXPECT_NE(s.find("data-x=\"50\" data-y=\"5\" cx=\"349.00\" cy=\"137.00\""), std::string::npos);
}
